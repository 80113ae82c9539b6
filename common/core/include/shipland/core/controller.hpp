// Backstepping landing law (16)-(27) with the asymmetric input saturation (10).
#pragma once

#include <cstdint>

#include "shipland/core/relative_model.hpp"
#include "shipland/core/types.hpp"

namespace shipland::core {

// Bounds of (10): lower = -U^-, upper = U^+, per input, in the units of U (docs/modelling.md M5).
struct SaturationBounds {
  Vec4 lower = Vec4(0.0, -2.0, -2.0, -6.0);
  Vec4 upper = Vec4(10.0, 6.0, 6.0, 6.0);
};

// (10): clamps U0 into the bounds. Bit i of *saturated_mask is set where input i was clipped.
Vec4 Saturate(const Vec4& U0, const SaturationBounds& bounds, std::uint8_t* saturated_mask);

struct ControllerParams {
  Vec4 k1 = Vec4(0.01, 0.1, 1.0, 2.0);  // diagonal of k1
  Vec4 k2 = Vec4(1.0, 3.5, 6.5, 6.5);   // diagonal of k2
  SaturationBounds bounds;
};

// The desired relative state e1d of (16) and its first two time derivatives.
struct Reference {
  Vec4 e1d = Vec4::Zero();
  Vec4 e1d_dot = Vec4::Zero();
  Vec4 e1d_ddot = Vec4::Zero();
};

struct ControlOutput {
  Vec4 U0 = Vec4::Zero();  // (26), before saturation
  Vec4 U = Vec4::Zero();   // (10), what the plant is asked for
  std::uint8_t saturated_mask = 0;
  Vec4 z1 = Vec4::Zero();         // (16)
  Vec4 z2 = Vec4::Zero();         // (17)
  Vec4 alpha = Vec4::Zero();      // (22)
  Vec4 alpha_dot = Vec4::Zero();  // (27)
};

class BacksteppingController {
 public:
  // Throws ParameterError for a gain that is not > 0 (docs/modelling.md M6) or bounds with
  // lower > upper.
  explicit BacksteppingController(const ControllerParams& params);

  // One evaluation of (16)-(27) and (10) at the current relative state, with the observer's
  // estimate D_hat.
  ControlOutput Compute(const RelativeState& rel, const Vec4& Dhat, const Reference& ref) const;

  const ControllerParams& params() const { return params_; }

 private:
  ControllerParams params_;
};

}  // namespace shipland::core
