// The 4-DOF relative model between quadrotor and vessel, eqs. (7)-(9) and (19).
//
// e1 = [z_e, phi_e, theta_e, psi_e] with z_e = z1 - z2 and eta_e = eta1 - eta2, where
// eta2 = [0, 0, psi2]; e2 = [dz_e, Omega_e] with Omega_e = Omega1 - R_r12 [0, 0, r2].
// The vessel's nominal heave and yaw accelerations are inputs (docs/modelling.md M3).
#pragma once

#include "shipland/core/disturbances.hpp"
#include "shipland/core/quadrotor.hpp"
#include "shipland/core/types.hpp"
#include "shipland/core/vessel.hpp"

namespace shipland::core {

// What the ship side knows and publishes about its motion (DESIGN, Samples).
struct VesselKinematics {
  double z2_m = 0.0;
  double psi2_rad = 0.0;
  double w2_mps = 0.0;
  double r2_radps = 0.0;
  double heave_acc_mps2 = 0.0;  // nominal dw2
  double yaw_acc_radps2 = 0.0;  // nominal dr2 (the r2' of (8))
};

VesselKinematics KinematicsOf(const VesselState& s, const VesselNominalAccel& a);

struct RelativeState {
  Vec4 e1 = Vec4::Zero();
  Vec4 e2 = Vec4::Zero();
  Vec4 e1_dot = Vec4::Zero();  // (19): R e2
  Vec4 f = Vec4::Zero();       // (8)-(9)
  Mat4 R = Mat4::Identity();   // (19): diag(1, R_r1)
  Mat4 R_inv = Mat4::Identity();
  Mat4 R_inv_dot = Mat4::Zero();  // d(R^-1)/dt
  double n = 1.0;                 // n(eta1) = cos(theta1) cos(phi1)
};

// (7)-(9) and (19) from the two vehicles' states.
RelativeState ComputeRelative(const QuadrotorParams& quad, const QuadrotorState& x1,
                              const VesselKinematics& vessel);

// d of (8): the part of the relative acceleration that the disturbance terms cause.
Vec4 ModelDisturbance(const QuadrotorParams& quad, const VesselParams& vessel, const Vec3& eta1_rad,
                      const QuadrotorDisturbanceTerms& dq, const VesselDisturbanceTerms& dv);

// U of (8) from thrust and torques (docs/modelling.md M5): U1 = n F_total / m1 is an acceleration,
// U2..U4 = M / I are angular accelerations.
Vec4 InputFromThrustTorque(const QuadrotorParams& quad, const Vec3& eta1_rad,
                           const QuadrotorInput& in);
// The inverse: F_total = m1 U1 / n, M = diag(Ix, Iy, Iz) [U2 U3 U4].
QuadrotorInput ThrustTorqueFromInput(const QuadrotorParams& quad, const Vec3& eta1_rad,
                                     const Vec4& U);

}  // namespace shipland::core
