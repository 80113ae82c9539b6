// The deck as the air side's roles use it (vessel.estimator, core/deck_estimator.hpp): each new
// deck sample, stamped with the step it first arrived at less the sensor's latency, goes into
// the estimator, and every step reads the estimate at its own step in place of the sample's
// heave, heave rate and acceleration, roll, pitch and their rates. The observer and the
// controller each hold one: on the same samples at the same steps (lockstep, `shipland sim`)
// the two estimates are the same numbers. Off, the sample is used as it came.
#pragma once

#include <cstdint>
#include <optional>

#include "shipland/core/deck_estimator.hpp"
#include "shipland/core/state_io.hpp"
#include "shipland/sim/role.hpp"
#include "shipland/sim/scenario.hpp"

namespace shipland::sim {

class AirDeck {
 public:
  explicit AirDeck(const DeckEstimatorSettings& s);
  void Reset();
  // The vessel v as step k's law uses it: v itself (estimator off, or no sample yet), else v
  // with its deck the estimate at step k. A sample whose deck differs from the last one's is a
  // new measurement, taken k - latency; the same deck again is a sample held.
  const VesselSample& At(const VesselSample& v, std::int64_t k);
  // The estimate the last At gave (none with the estimator off or before a sample).
  const std::optional<core::DeckEstimate>& last() const { return last_; }
  void Save(core::StateWriter& w) const;
  void Restore(core::StateReader& r);

 private:
  DeckEstimatorSettings s_;
  std::optional<core::DeckEstimator> estimator_;
  core::DeckValues seen_{};
  bool any_ = false;
  VesselSample out_;
  std::optional<core::DeckEstimate> last_;
};

// The seven deck quantities of a sample, in core::DeckQuantity order.
core::DeckValues DeckValuesOf(const VesselSample& v);

}  // namespace shipland::sim
