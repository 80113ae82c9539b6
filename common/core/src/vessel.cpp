#include "shipland/core/vessel.hpp"

#include <cmath>

#include "shipland/core/checks.hpp"

namespace shipland::core {

VesselModel::VesselModel(const VesselParams& p) : params_(p) {
  RequirePositive("VesselParams.m11_kg", p.m11_kg);
  RequirePositive("VesselParams.m22_kg", p.m22_kg);
  RequirePositive("VesselParams.m33_kg", p.m33_kg);
  RequirePositive("VesselParams.m44_kgm2", p.m44_kgm2);
  RequireNonNegative("VesselParams.d11", p.d11);
  RequireNonNegative("VesselParams.d22", p.d22);
  RequireNonNegative("VesselParams.d33", p.d33);
  RequireNonNegative("VesselParams.d44", p.d44);
  RequireFinite("VesselParams.tau_x_N", p.tau_x_N);
  RequireFinite("VesselParams.tau_y_N", p.tau_y_N);
  RequireFinite("VesselParams.tau_z_Nm", p.tau_z_Nm);
}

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
  // (6) as docs/modelling.md M1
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
