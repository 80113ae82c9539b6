// Vessel 4-DOF model (surge, sway, heave, yaw), eqs. (5)-(6) of the paper read as docs/modelling.md
// M1: Fossen's surface-vessel Coriolis terms plus a decoupled, damped heave. Roll and pitch are
// zero, so J' = [0 0 1] and R'_r2 = I.
#pragma once

#include <Eigen/Core>

#include "shipland/core/types.hpp"

namespace shipland::core {

struct VesselParams {
  double m11_kg = 200.0, m22_kg = 250.0, m33_kg = 90.0, m44_kgm2 = 80.0;  // M1, M2
  double d11 = 70.0, d22 = 100.0, d33 = 60.0, d44 = 50.0;                 // D1, D2
  double tau_x_N = 15.0, tau_y_N = 10.0, tau_z_Nm = 5.0;                  // Gamma1, Gamma2
};

struct VesselState {
  double x2_m = 0.0, y2_m = 0.0;  // horizontal position in E
  double z2_m = 0.0;              // heave (altitude of the deck reference point), up
  double psi2_rad = 0.0;          // heading
  double u2_mps = 0.0, v2_mps = 0.0, w2_mps = 0.0;  // V2 in B2
  double r2_radps = 0.0;                            // yaw rate

  using Packed = Eigen::Matrix<double, 8, 1>;
  Packed Pack() const;
  static VesselState Unpack(const Packed& x);
};

// The deck's attitude (roll phi2, pitch theta2) and rates: zero for the paper's vessel
// (docs/modelling.md M1), from the waves for a vessel in waves (core/waves.hpp).
struct DeckAttitude {
  double roll_rad = 0.0, pitch_rad = 0.0;
  double roll_rate_radps = 0.0, pitch_rate_radps = 0.0;
};

// What a deck motion sensor got wrong at one instant: measured less true (docs/modelling.md
// W5). Zero without a sensor.
struct DeckSensorError {
  double z2_m = 0.0, w2_mps = 0.0, heave_acc_mps2 = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0, roll_rate_radps = 0.0, pitch_rate_radps = 0.0;
};

// The disturbance terms of (6): d_tf = [d_t1, d_t2, d_t3], d_tm = [0, 0, d_t4].
struct VesselDisturbanceTerms {
  Vec3 d_tf = Vec3::Zero();
  double d_t4 = 0.0;
};

// The vessel's nominal accelerations: (6) without its disturbance terms (docs/modelling.md M3).
// These are what the ship side publishes and what f of (8) uses.
struct VesselNominalAccel {
  double heave_mps2 = 0.0;  // dw2 without d_t3: -d33 w2 / m33
  double yaw_radps2 = 0.0;  // dr2 without d_t4: the r2' of (8)
};

class VesselModel {
 public:
  // Throws ParameterError for an inertia that is not > 0, a damping < 0 or a thrust that is
  // not finite.
  explicit VesselModel(const VesselParams& params);

  // (5)-(6) with the disturbance terms already evaluated.
  VesselState::Packed Derivative(const VesselState::Packed& x,
                                 const VesselDisturbanceTerms& d) const;
  VesselNominalAccel NominalAccel(const VesselState& s) const;

  const VesselParams& params() const { return params_; }

 private:
  VesselParams params_;
};

}  // namespace shipland::core
