// Wind (core/wind.hpp): the Dryden turbulence has MIL-F-8785C's variances and correlation at
// the given height and speed over a long run; one seed is one wind; drag is 0.5 rho CdA |v| v
// in the body axes with its moment from the centre of pressure; the discrete gust and the
// ship's airwake have their documented forms.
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
  const Vec3 v = calm.VelocityE(0.0);
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), -8.0, 1e-12);
  EXPECT_NEAR(v.z(), 0.0, 1e-12);
  p.intensity = 1.0;
  WindField a(p, 0.001), b(p, 0.001);
  for (int i = 0; i < 1000; ++i) {
    a.Advance();
    b.Advance();
  }
  EXPECT_EQ(a.VelocityE(0.0), b.VelocityE(0.0));
  a.Reset();
  WindField c(p, 0.001);
  EXPECT_EQ(a.VelocityE(0.0), c.VelocityE(0.0));
  p.seed = 3;
  WindField d(p, 0.001);
  EXPECT_NE(d.VelocityE(0.0), c.VelocityE(0.0));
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

// The airwake (docs/modelling.md M15) at given points against its form: a headwind of 15 m/s over
// a ship heading +y at 5 m/s, the hangar's face 10 m forward of the reference point, 6 m high and
// 12 m wide. Behind the face at hangar-top height the share is exp(-xi / 2) (the onset long
// passed), beside the wake and above the roof it falls by the shear layers' Gaussian, ahead of
// the face it is zero; the velocity it adds is -deficit f W less downwash f |W| upward plus the
// turbulence's intensity f |W| n.
TEST(Airwake, ItsShareAndVelocityFollowTheDocumentedForm) {
  AirwakeParams p;
  p.intensity = 0.0;  // the mean wake first
  Airwake wake(p, 0.01);
  ShipAir ship;
  ship.origin_E = Vec3(100.0, 200.0, 0.4);    // the deck heaved 0.4 m
  ship.psi_rad = 3.14159265358979323846 / 2;  // bow toward +y
  ship.velocity_E = Vec3(0.0, 5.0, 0.0);
  const Vec3 air(0.0, -10.0, 0.0);  // from ahead: 15 m/s over the deck toward the stern
  const Vec3 face = ship.origin_E + Vec3(0.0, 10.0, 0.0);
  const double H = 6.0;
  auto at = [&](double aft_m, double port_m, double up_m) -> Vec3 {
    // aft along -y, port along -x for a ship heading +y.
    return face + Vec3(-port_m, -aft_m, up_m);
  };
  const double onset = 1.0 - std::exp(-(12.0 / H) / 0.05);
  EXPECT_NEAR(wake.Share(at(12.0, 0.0, 3.0), ship, air), onset * std::exp(-1.0), 1e-12);
  EXPECT_NEAR(wake.Share(at(6.0, 5.0, 6.0), ship, air),
              (1.0 - std::exp(-1.0 / 0.05)) * std::exp(-0.5), 1e-12);
  // 3 m beyond the wake's half-width (6 m) to port: (0.5 H) / (0.3 H) shear widths out.
  EXPECT_NEAR(wake.Share(at(12.0, 9.0, 3.0), ship, air),
              onset * std::exp(-1.0) * std::exp(-std::pow(0.5 / 0.3, 2)), 1e-12);
  // 1.8 m above the roof: one shear width.
  EXPECT_NEAR(wake.Share(at(12.0, 0.0, 7.8), ship, air), onset * std::exp(-1.0) * std::exp(-1.0),
              1e-12);
  EXPECT_EQ(wake.Share(at(-1.0, 0.0, 3.0), ship, air), 0.0) << "ahead of the face";
  const double f = wake.Share(at(12.0, 0.0, 3.0), ship, air);
  const Vec3 v = wake.VelocityE(at(12.0, 0.0, 3.0), ship, air);
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), -0.5 * f * -15.0, 1e-12);  // the deficit opposes the relative wind
  EXPECT_NEAR(v.z(), -0.1 * f * 15.0, 1e-12);
  // With intensity: the added turbulence has sd intensity f |W| per axis over a long run.
  p.intensity = 0.15;
  Airwake gusty(p, 0.01);
  double sq = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    gusty.Advance(15.0);
    const Vec3 g = gusty.VelocityE(at(12.0, 0.0, 3.0), ship, air) - v;
    sq += g.x() * g.x();
  }
  const double sd = std::sqrt(sq / n);
  std::printf("wake turbulence sd %.4f m/s (form %.4f)\n", sd, 0.15 * f * 15.0);
  EXPECT_NEAR(sd / (0.15 * f * 15.0), 1.0, 0.05);
  p.deficit = 1.5;
  EXPECT_THROW(Airwake bad(p, 0.01), ParameterError);
}

// The discrete gust: 1-cosine over its rise, then held, from its direction.
TEST(Wind, TheDiscreteGustIsOneMinusCosineThenHeld) {
  WindParams p;
  p.gust_speed_mps = 4.0;
  p.gust_from_rad = 0.0;  // from +x: toward -x
  p.gust_start_s = 10.0;
  p.gust_rise_s = 2.0;
  EXPECT_EQ(DiscreteGustE(p, 9.0), Vec3::Zero());
  EXPECT_NEAR(DiscreteGustE(p, 11.0).x(), -2.0, 1e-12);
  EXPECT_NEAR(DiscreteGustE(p, 12.0).x(), -4.0, 1e-12);
  EXPECT_NEAR(DiscreteGustE(p, 60.0).x(), -4.0, 1e-12);
  EXPECT_NEAR(DiscreteGustE(p, 60.0).y(), 0.0, 1e-12);
}

}  // namespace
}  // namespace shipland::core
