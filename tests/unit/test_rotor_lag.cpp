// Rotor lag (core/rotor_lag.hpp): the thrust and torques follow a step in their command as
// first-order lags with their own time constants, exactly over any step length; the first
// command is applied at once; a time constant of 0 is no lag; negative ones are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "shipland/core/checks.hpp"
#include "shipland/core/rotor_lag.hpp"

namespace shipland::core {
namespace {

QuadrotorInput Command(double F, double Mx, double My, double Mz) {
  QuadrotorInput u;
  u.F_total_N = F;
  u.M_B_Nm = Vec3(Mx, My, Mz);
  return u;
}

TEST(RotorLag, AStepIsFollowedWithEachAxissTimeConstant) {
  RotorLagParams p;
  p.thrust_s = 0.03;
  p.torque_s = Vec3(0.02, 0.04, 0.0);
  RotorLag lag(p);
  const double dt = 0.001;
  // The first command is taken as applied: no start-up transient.
  const QuadrotorInput first = lag.Step(Command(19.6, 0, 0, 0), dt);
  EXPECT_DOUBLE_EQ(first.F_total_N, 19.6);
  // A step to 29.6 N and 1 Nm on each axis: after t, 1 - exp(-t / tau) of it.
  const QuadrotorInput u = Command(29.6, 1, 1, 1);
  double t = 0.0;
  for (int i = 0; i < 30; ++i, t += dt) lag.Step(u, dt);
  EXPECT_NEAR(lag.applied().F_total_N, 19.6 + 10.0 * (1.0 - std::exp(-t / 0.03)), 1e-12);
  EXPECT_NEAR(lag.applied().M_B_Nm.x(), 1.0 - std::exp(-t / 0.02), 1e-12);
  EXPECT_NEAR(lag.applied().M_B_Nm.y(), 1.0 - std::exp(-t / 0.04), 1e-12);
  EXPECT_DOUBLE_EQ(lag.applied().M_B_Nm.z(), 1.0);  // tau 0: at once
  // One time constant in: 63.2 % of the step.
  EXPECT_NEAR((lag.applied().F_total_N - 19.6) / 10.0, 0.632, 1e-3);
  // What a step applies is the lag's mean over it: between its ends, and exact for any dt.
  RotorLag a(p), b(p);
  a.Step(Command(0, 0, 0, 0), 0.01);
  b.Step(Command(0, 0, 0, 0), 0.01);
  const QuadrotorInput mean = a.Step(Command(10, 0, 0, 0), 0.01);
  EXPECT_NEAR(mean.F_total_N, 10.0 - 10.0 * 0.03 / 0.01 * (1.0 - std::exp(-0.01 / 0.03)), 1e-12);
  EXPECT_GT(mean.F_total_N, 0.0);
  EXPECT_LT(mean.F_total_N, a.applied().F_total_N);
  for (int i = 0; i < 10; ++i) b.Step(Command(10, 0, 0, 0), 0.001);
  EXPECT_NEAR(a.applied().F_total_N, b.applied().F_total_N, 1e-12);
  // Reset: the next command is applied at once again.
  lag.Reset();
  EXPECT_DOUBLE_EQ(lag.Step(Command(5, 0, 0, 0), dt).F_total_N, 5.0);
}

TEST(RotorLag, NegativeTimeConstantsAreRefusedByName) {
  RotorLagParams p;
  p.thrust_s = -0.01;
  try {
    RotorLag lag(p);
    FAIL() << "accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("thrust_time_constant_s"), std::string::npos);
  }
  p.thrust_s = 0.03;
  p.torque_s = Vec3(0.03, -1.0, 0.03);
  EXPECT_THROW(RotorLag lag(p), ParameterError);
}

}  // namespace
}  // namespace shipland::core
