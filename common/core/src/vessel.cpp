#include "shipland/core/vessel.hpp"

#include <cmath>

namespace shipland::core {

VesselState::Packed VesselState::Pack() const {
  Packed x;
  x << x2_m, y2_m, z2_m, psi2_rad, u2_mps, v2_mps, w2_mps, r2_radps;
  return x;
}

VesselState VesselState::Unpack(const Packed& x) {
  VesselState s;
  s.x2_m = x[0];
  s.y2_m = x[1];
  s.z2_m = x[2];
  s.psi2_rad = x[3];
  s.u2_mps = x[4];
  s.v2_mps = x[5];
  s.w2_mps = x[6];
  s.r2_radps = x[7];
  return s;
}

VesselState::Packed VesselModel::Derivative(const VesselState::Packed& x,
                                            const VesselDisturbanceTerms& d) const {
  const VesselParams& p = params_;
  const double psi = x[3], u = x[4], v = x[5], w = x[6], r = x[7];
  VesselState::Packed dx;
  dx[0] = u * std::cos(psi) - v * std::sin(psi);
  dx[1] = u * std::sin(psi) + v * std::cos(psi);
  dx[2] = w;  // (5) with J' = [0 0 1]
  dx[3] = r;  // (5) with R'_r2 = I
  // (6) as READING 1
  dx[4] = (p.m22_kg * v * r - p.d11 * u + p.tau_x_N + d.d_tf.x()) / p.m11_kg;
  dx[5] = (-p.m11_kg * u * r - p.d22 * v + p.tau_y_N + d.d_tf.y()) / p.m22_kg;
  dx[6] = (-p.d33 * w + d.d_tf.z()) / p.m33_kg;
  dx[7] = ((p.m11_kg - p.m22_kg) * u * v - p.d44 * r + p.tau_z_Nm + d.d_t4) / p.m44_kgm2;
  return dx;
}

VesselNominalAccel VesselModel::NominalAccel(const VesselState& s) const {
  const VesselParams& p = params_;
  VesselNominalAccel a;
  a.heave_mps2 = -p.d33 * s.w2_mps / p.m33_kg;
  a.yaw_radps2 =
      (p.tau_z_Nm - p.d44 * s.r2_radps + (p.m11_kg - p.m22_kg) * s.u2_mps * s.v2_mps) / p.m44_kgm2;
  return a;
}

}  // namespace shipland::core
