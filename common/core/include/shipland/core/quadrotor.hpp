// Quadrotor 6-DOF rigid-body model, eqs. (1)-(3) of the paper.
//
// Frames: E is the earth frame with z up (altitude), B1 the quadrotor body frame. Z-Y-X Euler
// angles eta1 = [phi, theta, psi]. Thrust F = [0, 0, F_total] acts along body z (docs/modelling.md
// M10).
#pragma once

#include <Eigen/Core>

#include "shipland/core/types.hpp"

namespace shipland::core {

struct QuadrotorParams {
  double mass_kg = 2.0;                              // m1
  Vec3 inertia_kgm2 = Vec3(1.2416, 1.2416, 2.4832);  // diag(Ix, Iy, Iz)
  Vec3 Kt_Ns_per_m = Vec3::Constant(0.01);           // translational friction K_t
  Vec3 Kr_Nms_per_rad = Vec3::Constant(0.001);       // rotational friction K_r
  double gravity_mps2 = 9.8;                         // g_s
};

struct QuadrotorState {
  Vec3 p_E_m = Vec3::Zero();          // position in E; p_E_m.z() is the altitude z1
  Vec3 eta_rad = Vec3::Zero();        // eta1 = [phi1, theta1, psi1]
  Vec3 V_B_mps = Vec3::Zero();        // V1 = [u1, v1, w1] in B1
  Vec3 Omega_B_radps = Vec3::Zero();  // Omega1 = [p1, q1, r1] in B1

  using Packed = Eigen::Matrix<double, 12, 1>;
  Packed Pack() const;
  static QuadrotorState Unpack(const Packed& x);
};

// What the plant is driven by: total thrust and body torques, held over a step.
struct QuadrotorInput {
  double F_total_N = 0.0;
  Vec3 M_B_Nm = Vec3::Zero();  // T = [Mx, My, Mz]
};

// Rotation from B1 to E, R_t1 = Rz(psi) Ry(theta) Rx(phi).
Mat3 BodyToEarth(const Vec3& eta_rad);
// m(eta1): the last row of BodyToEarth, as a row vector (Section II-A).
Eigen::Matrix<double, 1, 3> AltitudeRow(const Vec3& eta_rad);
// R_r1 of (2): Euler-angle rates from body rates, eta_dot = R_r1 Omega.
Mat3 EulerRateMatrix(const Vec3& eta_rad);
// R_r1^-1 = R_r12 (Section II-B): body rates from Euler-angle rates.
Mat3 EulerRateMatrixInverse(const Vec3& eta_rad);
// d(R_r1^-1)/dt given the Euler-angle rates.
Mat3 EulerRateMatrixInverseDot(const Vec3& eta_rad, const Vec3& eta_dot_radps);

class QuadrotorModel {
 public:
  // Throws ParameterError for a mass, inertia or gravity that is not > 0, or a friction < 0.
  explicit QuadrotorModel(const QuadrotorParams& params);

  // Time derivative of the state under (1) and (3), with the disturbance force d_f (body, N)
  // and torque d_m (body, Nm) already evaluated.
  QuadrotorState::Packed Derivative(const QuadrotorState::Packed& x, const QuadrotorInput& u,
                                    const Vec3& d_f_N, const Vec3& d_m_Nm) const;

  const QuadrotorParams& params() const { return params_; }

 private:
  QuadrotorParams params_;
};

}  // namespace shipland::core
