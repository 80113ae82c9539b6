// Nonlinear disturbance observer, eq. (13), for the lumped disturbance D of (11)-(12).
//
// Discretisation. With D_hat = z + L e2, (13) is dD_hat/dt = L (de2/dt - f - U0 - D_hat), the
// form behind (14). Per channel, with f + U0 held over the step (zero-order hold) and e2
// moving at the constant rate (e2_k - e2_{k-1}) / dt across it, the exact solution is
//   D_hat_k = a D_hat_{k-1} + (1 - a) ((e2_k - e2_{k-1}) / dt - f_{k-1} - U0_{k-1}),
// with a = exp(-l dt), for any dt > 0. For a constant D the error D - D_hat then decays as
// exp(-L t) exactly, as (15) says. The state z of (13) is kept, with z(0) = -L e2(0) so that
// D_hat(0) = 0 (docs/modelling.md M9).
//
// The split (docs/modelling.md M12). The same solution is
//   D_hat_k = base_k + gain .* e2_k,   gain = (1 - a) / dt,
//   base_k  = a D_hat_{k-1} - (1 - a) (e2_{k-1} / dt + f_{k-1} + U0_{k-1}),
// where base_k needs only what is known at step k-1 (and the command of step k-1). The observer
// publishes base and gain once step k-1 is known; whoever has e2_k (the controller computes it
// anyway) completes the estimate with one multiply-add per channel. Update is Predict followed
// by Complete, so the one-piece and the split estimate are one computation.
#pragma once

#include "shipland/core/relative_model.hpp"
#include "shipland/core/state_io.hpp"
#include "shipland/core/types.hpp"

namespace shipland::core {

struct ObserverParams {
  Vec4 L = Vec4::Constant(0.3);  // diagonal of L, 1/s
};

// D_hat at the end of a step, less its feedthrough term: D_hat = base + gain .* e2 at that end.
struct ObserverPrediction {
  Vec4 base = Vec4::Zero();
  Vec4 gain = Vec4::Zero();
  // The estimate at the end of the step from its e2 there.
  Vec4 Complete(const Vec4& e2) const { return base + gain.cwiseProduct(e2); }
};

class DisturbanceObserver {
 public:
  // Throws ParameterError for a gain of L that is not > 0.
  explicit DisturbanceObserver(const ObserverParams& params);

  // Starts at the relative state of t = 0 with D_hat(0) = 0.
  void Reset(const RelativeState& rel0);
  // Advances over one step of length dt ending at rel_k. U0_prev is the unsaturated command
  // that was held over that step; f of the step's start is remembered from the last call.
  const Vec4& Update(const RelativeState& rel_k, const Vec4& U0_prev, double dt_s);
  // The part of D_hat at the end of a step of length dt_s (> 0) that is known at its start,
  // U0 the unsaturated command held over it.
  ObserverPrediction Predict(const Vec4& U0, double dt_s) const;
  // Ends the step at rel_k with p, a prediction from the state at its start.
  const Vec4& Complete(const RelativeState& rel_k, const ObserverPrediction& p);

  const Vec4& Dhat() const { return Dhat_; }
  const Vec4& z() const { return z_; }
  const ObserverParams& params() const { return params_; }
  // z, D_hat and what the next step remembers of this one (core/state_io.hpp).
  void Save(StateWriter& w) const;
  void Restore(StateReader& r);

 private:
  ObserverParams params_;
  Vec4 z_ = Vec4::Zero();
  Vec4 Dhat_ = Vec4::Zero();
  Vec4 e2_prev_ = Vec4::Zero();
  Vec4 f_prev_ = Vec4::Zero();
};

}  // namespace shipland::core
