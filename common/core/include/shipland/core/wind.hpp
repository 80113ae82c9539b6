// Wind and turbulence at the quadrotor (docs/modelling.md M14), and the drag they make on it.
// A mean wind in E (its speed and the direction it blows from) plus Dryden turbulence of
// MIL-F-8785C's low-altitude form in the mean wind's axes (u along it, v across, w up):
// sigma_w = 0.1 W20 (the mean speed taken as the wind at 20 ft), sigma_u = sigma_v = sigma_w /
// (0.177 + 0.000823 h)^0.4, L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2 (h in ft), as
// time series by the frozen field at the mean speed: u from a first-order filter of time
// constant L_u / V, v and w from (1 + sqrt(3) T s) / (1 + T s)^2 with T = L / V, each driven by
// seeded white noise and advanced exactly (core/lti.hpp) once per noise step. A discrete gust
// of MIL-F-8785C's 1-cosine shape may join the mean wind, and a ship's airwake (M15) the air
// behind its superstructure.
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
  // Wind over the deck (the ship-helicopter convention): speed_mps and from_rad are the air's
  // relative to the ship, from_rad from its bow (to port positive); the air in E is that turned by
  // the ship's heading plus the ship's velocity. Else both are in E.
  bool over_deck = false;
  // A discrete gust joining the mean wind: 1-cosine from gust_start_s over gust_rise_s to
  // gust_speed_mps from gust_from_rad, then held (a step gust); none with gust_speed_mps 0.
  double gust_speed_mps = 0.0, gust_from_rad = 0.0, gust_start_s = 0.0, gust_rise_s = 1.0;
};

// The discrete gust of p at t_s in E.
Vec3 DiscreteGustE(const WindParams& p, double t_s);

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
  // The air's velocity in E at t_s: the mean wind, the discrete gust and the turbulence held
  // since the last Advance; its directions turned by frame_rad (over_deck: the ship's heading,
  // whose velocity the caller adds).
  Vec3 VelocityE(double t_s, double frame_rad = 0.0) const;
  // The turbulence in the wind's axes [u, v, w].
  const Vec3& gust() const { return gust_; }
  const DrydenScales& scales() const { return scales_; }
  const WindParams& params() const { return p_; }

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

// A ship's airwake (docs/modelling.md M15): behind a bluff superstructure (the hangar) the wind
// over the deck loses speed, turns downward and gains turbulence, fading downstream over a few
// hangar heights and at the wake's edges (its shear layers). In the level ship frame (B2 without
// roll and pitch), with the hangar's aft face centre at deck height c, W the relative wind over
// the deck (horizontal: the air less the ship's velocity) and w its direction: xi = (p - c).w /
// H downstream, eta = |(p - c) x w| / H across, zeta = (p - c).z / H up, the wake's share
//   f = (1 - exp(-xi / 0.05)) exp(-xi / recovery) e(eta, B / 2H) e(zeta, 1) for xi > 0, else 0,
// e(s, s0) = 1 for |s| <= s0 and exp(-((|s| - s0) / shear)^2) beyond; the air there gains
//   -deficit f W - downwash f |W| e_z + intensity f |W| n,
// n three unit-variance first-order Gauss-Markov processes of time constant H / |W|.
struct AirwakeParams {
  double hangar_x_m = 10.0;       // the face's centre, forward of the vessel's reference point (B2)
  double hangar_y_m = 0.0;        // to port
  double hangar_height_m = 6.0;   // H, above the deck
  double hangar_width_m = 12.0;   // B
  double deficit = 0.5;           // the share of W lost just aft of the face
  double recovery_heights = 2.0;  // the deficit's e-folding length downstream, in H
  double downwash = 0.1;          // the downward velocity there, a share of |W|
  double intensity = 0.15;        // the turbulence added there, a share of |W|
  double shear_heights = 0.3;     // the edges' width, in H
  std::uint64_t seed = 3000;
};

// The ship's pose and velocity for the wake: its reference point on the deck, heading, velocity.
struct ShipAir {
  Vec3 origin_E = Vec3::Zero();
  double psi_rad = 0.0;
  Vec3 velocity_E = Vec3::Zero();
};

class Airwake {
 public:
  // dt_s: the noise step. Throws ParameterError for a height, width, recovery or shear <= 0, a
  // deficit outside [0, 1], a negative downwash or intensity.
  Airwake(const AirwakeParams& p, double dt_s);
  void Reset();
  // The wake's turbulence one step on, its time constant H / |W| from the relative wind now.
  void Advance(double wind_over_deck_mps);
  // f at p_E with the ship at `ship` and the air (without the wake) `air_E` there.
  double Share(const Vec3& p_E, const ShipAir& ship, const Vec3& air_E) const;
  // What the wake adds to air_E at p_E.
  Vec3 VelocityE(const Vec3& p_E, const ShipAir& ship, const Vec3& air_E) const;
  const AirwakeParams& params() const { return p_; }

 private:
  AirwakeParams p_;
  double dt_s_;
  GaussianNoise noise_;
  Vec3 n_ = Vec3::Zero();
};

}  // namespace shipland::core
