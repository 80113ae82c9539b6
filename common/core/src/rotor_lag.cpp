#include "shipland/core/rotor_lag.hpp"

#include <cmath>

#include "shipland/core/checks.hpp"

namespace shipland::core {

RotorLag::RotorLag(const RotorLagParams& p) : p_(p) {
  RequireNonNegative("quadrotor.rotor_lag.thrust_time_constant_s", p.thrust_s);
  RequireNonNegative("quadrotor.rotor_lag.torque_time_constant_s", p.torque_s);
}

namespace {
// y over dt toward u with time constant tau (tau 0: u at once): its mean over the step, and y
// at its end.
double Toward(double& y, double u, double tau, double dt) {
  if (!(tau > 0.0)) return y = u;
  const double decay = std::exp(-dt / tau);
  const double mean = u + (y - u) * tau / dt * (1.0 - decay);
  y = u + (y - u) * decay;
  return mean;
}
}  // namespace

QuadrotorInput RotorLag::Step(const QuadrotorInput& command, double dt_s) {
  if (!started_) {
    applied_ = command;
    started_ = true;
  }
  QuadrotorInput mean;
  mean.F_total_N = Toward(applied_.F_total_N, command.F_total_N, p_.thrust_s, dt_s);
  for (int i = 0; i < 3; ++i) {
    mean.M_B_Nm[i] = Toward(applied_.M_B_Nm[i], command.M_B_Nm[i], p_.torque_s[i], dt_s);
  }
  return mean;
}

void RotorLag::Save(StateWriter& w) const {
  w.Tag("rotor lag");
  w.Put(started_);
  w.Put(applied_.F_total_N);
  w.Put(applied_.M_B_Nm);
}

void RotorLag::Restore(StateReader& r) {
  r.Expect("rotor lag");
  started_ = r.Bool("rotor lag started");
  r.Get(applied_.F_total_N, "rotor lag thrust");
  r.Get(applied_.M_B_Nm, "rotor lag torques");
}

}  // namespace shipland::core
