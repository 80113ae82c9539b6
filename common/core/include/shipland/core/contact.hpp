// Landing-gear contact with a moving deck (docs/modelling.md L4): four feet under the quadrotor,
// each a compressive spring-damper along the deck's normal with viscous friction along the deck
// capped by Coulomb's law, against the deck plane through the vessel's reference point. The
// deck's motion over a control step is extrapolated from one vessel sample (its position,
// heading, roll and pitch with their rates and the heave acceleration), as the plant has it.
#pragma once

#include "shipland/core/quadrotor.hpp"
#include "shipland/core/types.hpp"

namespace shipland::core {

struct GearParams {
  double height_m = 0.2;              // centre of mass to the feet, along body -z
  double half_span_m = 0.25;          // feet at (+-a, +-a) in B1
  double stiffness_N_per_m = 2000.0;  // per foot, along the deck's normal
  double damping_Ns_per_m = 45.0;     // per foot, along the normal (no pull)
  double friction_Ns_per_m = 20.0;    // per foot, along the deck (viscous)
  double friction_coefficient = 0.8;  // the friction is at most this times the normal load
};

// The deck at one instant, in E.
struct DeckPose {
  Vec3 origin_E = Vec3::Zero();    // the vessel's reference point (x2, y2, z2)
  Vec3 velocity_E = Vec3::Zero();  // of that point
  Mat3 R = Mat3::Identity();       // B2 -> E: Rz(psi2) Ry(theta2) Rx(phi2)
  Vec3 omega_E = Vec3::Zero();     // the deck's angular velocity
  // Velocity in E of the deck's point at p_E.
  Vec3 PointVelocity(const Vec3& p_E) const { return velocity_E + omega_E.cross(p_E - origin_E); }
  // Height of p_E above the deck plane, along its normal.
  double Height(const Vec3& p_E) const { return R.col(2).dot(p_E - origin_E); }
};

// One vessel sample, from which the deck is extrapolated over the next control step: position
// and heading at constant rates, heave at constant acceleration, roll and pitch at constant
// rates (docs/modelling.md L4). Past kHoldAfterS (a sample that stopped coming: a frozen or
// dead vessel_motion in realtime) the deck stays where the extrapolation had it then, at rest:
// a quadratic carried on for seconds would put it metres away.
struct DeckTrack {
  static constexpr double kHoldAfterS = 0.1;
  double t0_s = 0.0;
  double x2_m = 0.0, y2_m = 0.0, z2_m = 0.0, psi2_rad = 0.0;
  double u2_mps = 0.0, v2_mps = 0.0, w2_mps = 0.0, r2_radps = 0.0;  // u2, v2 in B2
  double heave_acc_mps2 = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0, roll_rate_radps = 0.0, pitch_rate_radps = 0.0;
  DeckPose At(double t_s) const;
};

// Force and torque on the quadrotor, in B1.
struct Wrench {
  Vec3 F_B_N = Vec3::Zero();
  Vec3 M_B_Nm = Vec3::Zero();
};

class GearContact {
 public:
  // Throws ParameterError for a height, span, stiffness or damping that is not > 0, a friction
  // < 0, or gear too stiff or too damped for the plant step (its fastest mode, FastestRate,
  // times plant_dt_s above kMaxRateStep; the message gives both).
  GearContact(const GearParams& gear, const QuadrotorParams& quad, double plant_dt_s);

  // The feet in B1.
  Vec3 Foot(int i) const;
  // The gear's wrench at state x (packed, QuadrotorState::Pack) against deck.
  Wrench At(const QuadrotorState::Packed& x, const DeckPose& deck) const;
  // The lowest foot's height above the deck plane (< 0: the gear is pressed into it).
  double Clearance(const QuadrotorState& x, const DeckPose& deck) const;
  const GearParams& params() const { return p_; }
  // The fastest mode of the gear on a level deck, rad/s: vertical, tilt and sliding, each as
  // the larger of its natural frequency and its damping rate.
  static double FastestRate(const GearParams& gear, const QuadrotorParams& quad);
  static constexpr double kMaxRateStep = 0.5;

 private:
  GearParams p_;
};

}  // namespace shipland::core
