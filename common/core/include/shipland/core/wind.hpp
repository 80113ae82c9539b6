// Wind and turbulence at the quadrotor (docs/modelling.md M14), and the drag they make on it.
// A mean wind in E (its speed and the direction it blows from) plus Dryden turbulence of
// MIL-F-8785C's low-altitude form in the mean wind's axes (u along it, v across, w up):
// sigma_w = 0.1 W20 (the mean speed taken as the wind at 20 ft), sigma_u = sigma_v = sigma_w /
// (0.177 + 0.000823 h)^0.4, L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2 (h in ft), as
// time series by the frozen field at the mean speed: u from a first-order filter of time
// constant L_u / V, v and w from (1 + sqrt(3) T s) / (1 + T s)^2 with T = L / V, each driven by
// seeded white noise and advanced exactly (core/lti.hpp) once per noise step.
#pragma once

#include <array>
#include <cstdint>

#include "shipland/core/disturbances.hpp"
#include "shipland/core/quadrotor.hpp"
#include "shipland/core/types.hpp"

namespace shipland::core {

struct WindParams {
  double speed_mps = 0.0;  // the mean wind, at the reference height
  double from_rad = 0.0;   // where it blows from, in E (0: from +x, blowing toward -x)
  double height_m = 10.0;  // the reference height above the sea, for the Dryden scales
  double intensity = 1.0;  // times MIL-F-8785C's sigmas (0: the mean wind alone)
  std::uint64_t seed = 2000;
};

// The Dryden scales of WindParams at its height and speed.
struct DrydenScales {
  double sigma_u = 0.0, sigma_v = 0.0, sigma_w = 0.0;  // m/s
  double L_u = 0.0, L_v = 0.0, L_w = 0.0;              // m
};
DrydenScales DrydenOf(const WindParams& p);

class WindField {
 public:
  // dt_s: the step at which the turbulence is drawn and held. Throws ParameterError for a
  // negative speed, intensity or height, or a step that is not > 0.
  WindField(const WindParams& p, double dt_s);
  void Reset();
  // The turbulence one step on (drawn from the generator's next numbers).
  void Advance();
  // The air's velocity in E now: the mean wind plus the turbulence held since the last Advance.
  Vec3 VelocityE() const;
  // The turbulence in the wind's axes [u, v, w].
  const Vec3& gust() const { return gust_; }
  const DrydenScales& scales() const { return scales_; }

 private:
  WindParams p_;
  DrydenScales scales_;
  GaussianNoise noise_;
  // u: x' = -x / T + noise; v, w: two states each of (1 + sqrt(3) T s) / (1 + T s)^2.
  double fu_ = 0.0, qu_ = 0.0;
  Eigen::Matrix2d Fv_, Qv_, Fw_, Qw_, Lv_, Lw_;  // L: Q's Cholesky factor
  Eigen::Vector2d cv_, cw_;                      // the outputs' rows, scaled to their sigmas
  double xu_ = 0.0;
  Eigen::Vector2d xv_ = Eigen::Vector2d::Zero(), xw_ = Eigen::Vector2d::Zero();
  Vec3 gust_ = Vec3::Zero();
};

// Drag on the quadrotor (quadrotor.drag): F = 0.5 rho CdA_i |v| v_i in its body axes, v the air's
// velocity relative to it; the moment of that force about the centre of mass from the centre of
// pressure.
struct DragParams {
  Vec3 cd_area_m2 = Vec3(0.03, 0.03, 0.05);  // Cd A per body axis
  double air_density_kgpm3 = 1.225;
  Vec3 center_of_pressure_m = Vec3::Zero();  // in B1, from the centre of mass
};
QuadrotorDisturbanceTerms DragOf(const DragParams& p, const Vec3& eta_rad, const Vec3& V_B_mps,
                                 const Vec3& air_E_mps);

}  // namespace shipland::core
