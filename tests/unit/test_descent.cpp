// Descent guidance (core/descent.hpp, docs/modelling.md L1-L2): the profile's derivatives are
// its own, within its bounds, and the backstepping law's alpha_dot (27) with a time-varying
// reference is the time derivative of its alpha (22) along a closed-loop descent.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "shipland/config/scenario_config.hpp"
#include "shipland/core/checks.hpp"
#include "shipland/core/descent.hpp"
#include "shipland/sim/simulator.hpp"
#include "text_fixture.hpp"

namespace core = shipland::core;
namespace sim = shipland::sim;

TEST(Descent, TheProfileHasItsDerivativesAndKeepsItsBounds) {
  const core::DescentParams p;  // hold 3 m, touchdown 0.2 m, 0.8 m/s, 0.3 m/s, 0.5 m/s^2
  const core::DescentProfile d(p);
  const double h = 1e-5, T = d.TouchdownTime();
  ASSERT_GT(T, 0.0);
  double peak_acc = 0.0, fastest = 0.0;
  for (double t = -1.0; t < T + 3.0; t += 0.0137) {
    const auto a = d.At(t - h), b = d.At(t + h), m = d.At(t);
    EXPECT_NEAR((b.z - a.z) / (2 * h), m.z_dot, 1e-6) << "t " << t;
    EXPECT_NEAR((b.z_dot - a.z_dot) / (2 * h), m.z_ddot, 1e-5) << "t " << t;
    peak_acc = std::max(peak_acc, std::abs(m.z_ddot));
    fastest = std::max(fastest, -m.z_dot);
    EXPECT_LE(m.z, p.hold_height_m + 1e-12);
  }
  EXPECT_LE(peak_acc, p.max_accel_mps2 + 1e-12);
  EXPECT_GT(peak_acc, 0.99 * p.max_accel_mps2) << "the bound is used";
  EXPECT_NEAR(fastest, p.descent_speed_mps, 1e-12);
  // It holds, then reaches the touchdown height at the touchdown speed, and goes on at it.
  EXPECT_DOUBLE_EQ(d.At(-2.0).z, p.hold_height_m);
  EXPECT_DOUBLE_EQ(d.At(0.0).z_dot, 0.0);
  EXPECT_NEAR(d.At(T).z, p.touchdown_height_m, 1e-12);
  EXPECT_NEAR(d.At(T).z_dot, -p.touchdown_speed_mps, 1e-12);
  EXPECT_NEAR(d.At(T + 1.0).z, p.touchdown_height_m - p.touchdown_speed_mps, 1e-12);
  // Continuous everywhere: no step in z or z_dot between neighbouring instants.
  for (double t = 0.0; t < T + 1.0; t += 1e-4) {
    EXPECT_NEAR(d.At(t + 1e-4).z, d.At(t).z, 1e-4 * p.descent_speed_mps + 1e-12);
    EXPECT_NEAR(d.At(t + 1e-4).z_dot, d.At(t).z_dot, 1e-4 * p.max_accel_mps2 + 1e-12);
  }
}

TEST(Descent, AHoldTooLowForTheBoundsIsRefusedWithTheLeastHeight) {
  core::DescentParams p;
  p.hold_height_m = 0.5;
  try {
    core::DescentProfile d(p);
    FAIL() << "accepted";
  } catch (const core::ParameterError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("landing.hold_height_m: 0.5 is not allowed"), std::string::npos) << w;
    EXPECT_NE(w.find("at least"), std::string::npos) << w;
  }
  p = core::DescentParams{};
  p.touchdown_speed_mps = 2.0;
  EXPECT_THROW(core::DescentProfile{p}, core::ParameterError);
}

// configs/sea_state_4.yaml's vehicle over a calm deck (no waves, no sensor), descending from
// 3 m at t = 1 s; alpha and alpha_dot of every control step from the simulator.
TEST(Descent, TheLawsAlphaDotIsTheDerivativeOfItsAlphaAlongADescent) {
  const std::string src = SHIPLAND_SOURCE_DIR;
  std::string text = shipland::testing::ReadText(src + "/configs/sea_state_4.yaml");
  text = shipland::testing::Replaced(text, "horizon_s: 180.0", "horizon_s: 8.0");
  text = text.substr(0, text.find("\nlanding:") + 1);  // the file's landing, replaced
  text += "landing: {hold_height_m: 3.0, descent_start_s: 1.0}\n";
  auto cfg = shipland::config::LoadScenarioText(text, src + "/configs/descent.yaml");
  cfg.scenario.waves.on = false;
  cfg.scenario.sensor.on = false;
  sim::Simulator s(cfg.scenario);
  std::vector<core::Vec4> alpha, alpha_dot;
  std::vector<double> z_ed;
  for (;;) {
    alpha.push_back(s.record().control.alpha);
    alpha_dot.push_back(s.record().control.alpha_dot);
    z_ed.push_back(s.controller().ReferenceAt(s.record().t_s).e1d[0]);
    if (s.Done()) break;
    s.Advance();
  }
  const double dt = cfg.scenario.sim.control_dt_s;
  double worst = 0.0, largest = 0.0;
  for (std::size_t k = 1; k + 1 < alpha.size(); ++k) {
    const core::Vec4 fd = (alpha[k + 1] - alpha[k - 1]) / (2 * dt);
    worst = std::max(worst, (fd - alpha_dot[k]).cwiseAbs().maxCoeff());
    largest = std::max(largest, alpha_dot[k].cwiseAbs().maxCoeff());
  }
  EXPECT_GT(largest, 0.1) << "the reference moves the law";
  EXPECT_LT(worst, 1e-3 * largest) << "largest |alpha_dot| " << largest;
  // The reference did descend through the touchdown height within the run.
  EXPECT_DOUBLE_EQ(z_ed.front(), 3.0);
  EXPECT_LT(z_ed.back(), 0.2);
}
