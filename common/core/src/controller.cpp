#include "shipland/core/controller.hpp"

#include "shipland/core/checks.hpp"

namespace shipland::core {

BacksteppingController::BacksteppingController(const ControllerParams& params) : params_(params) {
  RequirePositive("ControllerParams.k1", params.k1);
  RequirePositive("ControllerParams.k2", params.k2);
  RequireOrdered("ControllerParams.bounds", params.bounds.lower, params.bounds.upper);
}

Vec4 Saturate(const Vec4& U0, const SaturationBounds& b, std::uint8_t* mask) {
  Vec4 U;
  std::uint8_t m = 0;
  for (int i = 0; i < 4; ++i) {
    if (U0[i] > b.upper[i]) {
      U[i] = b.upper[i];
      m |= static_cast<std::uint8_t>(1u << i);
    } else if (U0[i] < b.lower[i]) {
      U[i] = b.lower[i];
      m |= static_cast<std::uint8_t>(1u << i);
    } else {
      U[i] = U0[i];
    }
  }
  if (mask != nullptr) *mask = m;
  return U;
}

ControlOutput BacksteppingController::Compute(const RelativeState& rel, const Vec4& Dhat,
                                              const Reference& ref) const {
  const Vec4& k1 = params_.k1;
  const Vec4& k2 = params_.k2;
  ControlOutput out;
  out.z1 = rel.e1 - ref.e1d;  // (16)
  const Vec4 inner = -k1.cwiseProduct(out.z1) + ref.e1d_dot;
  out.alpha = rel.R_inv * inner;  // (22)
  out.z2 = rel.e2 - out.alpha;    // (17)
  out.alpha_dot = rel.R_inv_dot * inner +
                  rel.R_inv * (-k1.cwiseProduct(rel.e1_dot - ref.e1d_dot) + ref.e1d_ddot);  // (27)
  out.U0 =
      -k2.cwiseProduct(out.z2) - rel.R.transpose() * out.z1 + out.alpha_dot - rel.f - Dhat;  // (26)
  out.U = Saturate(out.U0, params_.bounds, &out.saturated_mask);                             // (10)
  return out;
}

}  // namespace shipland::core
