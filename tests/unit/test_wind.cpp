// Wind (core/wind.hpp): the Dryden turbulence has MIL-F-8785C's variances and correlation at
// the given height and speed over a long run; one seed is one wind; drag is 0.5 rho CdA |v| v
// in the body axes with its moment from the centre of pressure.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "shipland/core/checks.hpp"
#include "shipland/core/wind.hpp"

namespace shipland::core {
namespace {

TEST(Wind, DrydenScalesAreMilF8785CsLowAltitudeForm) {
  WindParams p;
  p.speed_mps = 10.0;
  p.height_m = 10.0;  // 32.8 ft
  const DrydenScales s = DrydenOf(p);
  EXPECT_NEAR(s.sigma_w, 1.0, 1e-12);  // 0.1 W20
  const double k = 0.177 + 0.000823 * (10.0 / 0.3048);
  EXPECT_NEAR(s.sigma_u, 1.0 / std::pow(k, 0.4), 1e-12);
  EXPECT_NEAR(s.L_w, 10.0, 1e-9);
  EXPECT_NEAR(s.L_u, 10.0 / std::pow(k, 1.2), 1e-9);
  EXPECT_NEAR(s.L_u, 67.0, 0.5);  // about 220 ft
}

// Over 10^5 s at 10 m/s: each component's variance within 5 % of its sigma^2, and its
// correlation one time constant T = L / V apart what Dryden's correlation functions give there
// (u: exp(-1); v, w: (1 - 1/2) exp(-1)), within 0.025.
TEST(Wind, TheTurbulenceHasItsModelsVarianceAndLengthScale) {
  WindParams p;
  p.speed_mps = 10.0;
  p.height_m = 10.0;
  p.seed = 7;
  const double dt = 0.01;
  WindField w(p, dt);
  const DrydenScales s = w.scales();
  const double T[3] = {s.L_u / 10.0, s.L_v / 10.0, s.L_w / 10.0};
  const double sigma[3] = {s.sigma_u, s.sigma_v, s.sigma_w};
  const double expected_rho[3] = {std::exp(-1.0), 0.5 * std::exp(-1.0), 0.5 * std::exp(-1.0)};
  const auto n = static_cast<std::size_t>(1e5 / dt);
  std::vector<float> x[3];
  for (auto& v : x) v.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) x[c].push_back(static_cast<float>(w.gust()[c]));
    w.Advance();
  }
  for (int c = 0; c < 3; ++c) {
    double sum = 0.0, sq = 0.0;
    for (float v : x[c]) {
      sum += v;
      sq += static_cast<double>(v) * v;
    }
    const double mean = sum / n, var = sq / n - mean * mean;
    const auto lag = static_cast<std::size_t>(std::llround(T[c] / dt));
    double cov = 0.0;
    for (std::size_t i = 0; i + lag < n; ++i) cov += (x[c][i] - mean) * (x[c][i + lag] - mean);
    const double rho = cov / (n - lag) / var;
    std::printf(
        "component %d: sigma %.4f m/s (model %.4f), correlation at T = %.2f s: %.4f "
        "(model %.4f)\n",
        c, std::sqrt(var), sigma[c], T[c], rho, expected_rho[c]);
    EXPECT_NEAR(var / (sigma[c] * sigma[c]), 1.0, 0.05) << c;
    EXPECT_NEAR(rho, expected_rho[c], 0.025) << c;
  }
}

TEST(Wind, OneSeedIsOneWindAndTheMeanBlowsFromItsDirection) {
  WindParams p;
  p.speed_mps = 8.0;
  p.from_rad = 3.14159265358979323846 / 2;  // from +y: blowing toward -y
  p.intensity = 0.0;
  WindField calm(p, 0.001);
  const Vec3 v = calm.VelocityE();
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), -8.0, 1e-12);
  EXPECT_NEAR(v.z(), 0.0, 1e-12);
  p.intensity = 1.0;
  WindField a(p, 0.001), b(p, 0.001);
  for (int i = 0; i < 1000; ++i) {
    a.Advance();
    b.Advance();
  }
  EXPECT_EQ(a.VelocityE(), b.VelocityE());
  a.Reset();
  WindField c(p, 0.001);
  EXPECT_EQ(a.VelocityE(), c.VelocityE());
  p.seed = 3;
  WindField d(p, 0.001);
  EXPECT_NE(d.VelocityE(), c.VelocityE());
  p.speed_mps = -1.0;
  EXPECT_THROW(WindField bad(p, 0.001), ParameterError);
}

TEST(Wind, DragIsHalfRhoCdAVSquaredWithItsMoment) {
  DragParams p;
  p.cd_area_m2 = Vec3(0.03, 0.04, 0.05);
  p.center_of_pressure_m = Vec3(0.0, 0.0, 0.1);
  // Level, flying +x at 5 m/s through still air: the air comes at it from ahead.
  const auto d = DragOf(p, Vec3::Zero(), Vec3(5.0, 0.0, 0.0), Vec3::Zero());
  EXPECT_NEAR(d.d_f_N.x(), -0.5 * 1.225 * 0.03 * 25.0, 1e-12);
  EXPECT_NEAR(d.d_f_N.y(), 0.0, 1e-12);
  // r x F: (0, 0, 0.1) x (Fx, 0, 0) = (0, 0.1 Fx, 0).
  EXPECT_NEAR(d.d_m_Nm.y(), 0.1 * d.d_f_N.x(), 1e-12);
  // Hovering in a 10 m/s wind from -y (toward +y), yawed 90 deg: the air along body -x... the
  // force is the same magnitude along the air's direction in E.
  const Vec3 eta(0.0, 0.0, 3.14159265358979323846 / 2);
  const auto h = DragOf(p, eta, Vec3::Zero(), Vec3(0.0, 10.0, 0.0));
  const Vec3 F_E = BodyToEarth(eta) * h.d_f_N;
  EXPECT_NEAR(F_E.y(), 0.5 * 1.225 * 0.03 * 100.0, 1e-9);  // body x points along E y
  EXPECT_NEAR(F_E.x(), 0.0, 1e-9);
}

}  // namespace
}  // namespace shipland::core
