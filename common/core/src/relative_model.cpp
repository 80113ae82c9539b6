#include "shipland/core/relative_model.hpp"

#include <cmath>

namespace shipland::core {

VesselKinematics KinematicsOf(const VesselState& s, const VesselNominalAccel& a) {
  VesselKinematics k;
  k.z2_m = s.z2_m;
  k.psi2_rad = s.psi2_rad;
  k.w2_mps = s.w2_mps;
  k.r2_radps = s.r2_radps;
  k.heave_acc_mps2 = a.heave_mps2;
  k.yaw_acc_radps2 = a.yaw_radps2;
  return k;
}

RelativeState ComputeRelative(const QuadrotorParams& quad, const QuadrotorState& x1,
                              const VesselKinematics& v) {
  const Vec3& eta = x1.eta_rad;
  const Vec3& V = x1.V_B_mps;
  const Vec3& Omega = x1.Omega_B_radps;
  const Vec3& I = quad.inertia_kgm2;
  const Eigen::Matrix<double, 1, 3> m_row = AltitudeRow(eta);
  const Mat3 R_r1 = EulerRateMatrix(eta);
  const Mat3 R_r12 = EulerRateMatrixInverse(eta);
  const Vec3 eta_dot = R_r1 * Omega;  // (1)
  const Mat3 R_r12_dot = EulerRateMatrixInverseDot(eta, eta_dot);
  const Vec3 r2_vec(0.0, 0.0, v.r2_radps);
  const Vec3 r2_dot_vec(0.0, 0.0, v.yaw_acc_radps2);

  RelativeState rel;
  rel.e1 << x1.p_E_m.z() - v.z2_m, eta.x(), eta.y(), eta.z() - v.psi2_rad;
  const Vec3 Omega_e = Omega - R_r12 * r2_vec;  // (7)
  rel.e2 << m_row.dot(V) - v.w2_mps, Omega_e;

  rel.R.setIdentity();
  rel.R.block<3, 3>(1, 1) = R_r1;
  rel.R_inv.setIdentity();
  rel.R_inv.block<3, 3>(1, 1) = R_r12;
  rel.R_inv_dot.setZero();
  rel.R_inv_dot.block<3, 3>(1, 1) = R_r12_dot;
  rel.e1_dot = rel.R * rel.e2;  // (19)
  rel.n = std::cos(eta.y()) * std::cos(eta.x());

  // f1 of (8), with the vessel's nominal heave acceleration in place of -(d33/m33) w2.
  rel.f[0] = -m_row.dot(quad.Kt_Ns_per_m.cwiseProduct(V)) / quad.mass_kg - v.heave_acc_mps2 -
             quad.gravity_mps2;
  // f2 of (8) as docs/modelling.md M2.
  const Vec3 f2 = -quad.Kr_Nms_per_rad.cwiseProduct(Omega).cwiseQuotient(I) -
                  Omega.cross(I.cwiseProduct(Omega)).cwiseQuotient(I) - R_r12 * r2_dot_vec -
                  R_r12_dot * r2_vec;
  rel.f.tail<3>() = f2;
  return rel;
}

Vec4 ModelDisturbance(const QuadrotorParams& quad, const VesselParams& vessel, const Vec3& eta,
                      const QuadrotorDisturbanceTerms& dq, const VesselDisturbanceTerms& dv) {
  Vec4 d;
  d[0] = AltitudeRow(eta).dot(dq.d_f_N) / quad.mass_kg - dv.d_tf.z() / vessel.m33_kg;
  d.tail<3>() = dq.d_m_Nm.cwiseQuotient(quad.inertia_kgm2) -
                EulerRateMatrixInverse(eta) * Vec3(0.0, 0.0, dv.d_t4 / vessel.m44_kgm2);
  return d;
}

Vec4 InputFromThrustTorque(const QuadrotorParams& quad, const Vec3& eta, const QuadrotorInput& in) {
  Vec4 U;
  U[0] = std::cos(eta.y()) * std::cos(eta.x()) * in.F_total_N / quad.mass_kg;
  U.tail<3>() = in.M_B_Nm.cwiseQuotient(quad.inertia_kgm2);
  return U;
}

QuadrotorInput ThrustTorqueFromInput(const QuadrotorParams& quad, const Vec3& eta, const Vec4& U) {
  QuadrotorInput in;
  in.F_total_N = quad.mass_kg * U[0] / (std::cos(eta.y()) * std::cos(eta.x()));
  in.M_B_Nm = quad.inertia_kgm2.cwiseProduct(U.tail<3>());
  return in;
}

}  // namespace shipland::core
