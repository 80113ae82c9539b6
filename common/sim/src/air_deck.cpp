#include "shipland/sim/air_deck.hpp"

namespace shipland::sim {

core::DeckValues DeckValuesOf(const VesselSample& v) {
  return {v.kinematics.z2_m, v.kinematics.w2_mps,    v.kinematics.heave_acc_mps2, v.deck.roll_rad,
          v.deck.pitch_rad,  v.deck.roll_rate_radps, v.deck.pitch_rate_radps};
}

AirDeck::AirDeck(const DeckEstimatorSettings& s) : s_(s) {
  Reset();
}

void AirDeck::Reset() {
  estimator_.reset();
  if (s_.on) estimator_.emplace(s_.params);
  seen_ = {};
  any_ = false;
  last_.reset();
}

const VesselSample& AirDeck::At(const VesselSample& v, std::int64_t k) {
  if (!estimator_) return v;
  const core::DeckValues y = DeckValuesOf(v);
  if (!any_ || y != seen_) {
    estimator_->Add(k - estimator_->latency_steps(), y);
    seen_ = y;
    any_ = true;
  }
  const core::DeckEstimate e = estimator_->At(k);
  last_ = e;
  out_ = v;
  out_.kinematics.z2_m = e.value[core::kHeave];
  out_.kinematics.w2_mps = e.value[core::kHeaveRate];
  out_.kinematics.heave_acc_mps2 = e.value[core::kHeaveAcc];
  out_.state.z2_m = out_.kinematics.z2_m;
  out_.state.w2_mps = out_.kinematics.w2_mps;
  out_.deck.roll_rad = e.value[core::kRoll];
  out_.deck.pitch_rad = e.value[core::kPitch];
  out_.deck.roll_rate_radps = e.value[core::kRollRate];
  out_.deck.pitch_rate_radps = e.value[core::kPitchRate];
  return out_;
}

void AirDeck::Save(core::StateWriter& w) const {
  w.Tag("air deck");
  w.Put(estimator_.has_value());
  if (!estimator_) return;
  w.Put(any_);
  w.Put(seen_);
  estimator_->Save(w);
}

void AirDeck::Restore(core::StateReader& r) {
  r.Expect("air deck");
  if (r.Get<bool>("air deck on") != estimator_.has_value()) {
    throw core::StateError("air deck: the state and this scenario differ in vessel.estimator.on");
  }
  if (!estimator_) return;
  any_ = r.Bool("air deck seen");
  r.Get(seen_, "air deck last sample");
  estimator_->Restore(r);
  last_.reset();
}

}  // namespace shipland::sim
