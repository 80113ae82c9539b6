// The roles' state as bytes (sim/roles.hpp Save and Restore), for a restarted process that
// rejoins as the standby (docs/standby.md). Each part begins with a tag, so that a state of
// another layout fails at the part that differs; every value keeps its bytes, so that a
// lockstep run restored from a state goes on bit for bit.
#include <cmath>
#include <stdexcept>
#include <string>

#include "shipland/core/state_io.hpp"
#include "shipland/sim/deck_window.hpp"
#include "shipland/sim/failsafe.hpp"
#include "shipland/sim/landing.hpp"
#include "shipland/sim/over_deck.hpp"
#include "shipland/sim/roles.hpp"

namespace shipland::sim {

using core::StateError;
using core::StateReader;
using core::StateWriter;

namespace {

template <typename E>
E EnumOf(StateReader& r, const char* what, int count) {
  const auto v = r.Get<std::uint8_t>(what);
  if (v >= count) {
    throw StateError(std::string(what) + " = " + std::to_string(v) + " (at most " +
                     std::to_string(count - 1) + ")");
  }
  return static_cast<E>(v);
}

}  // namespace

void Role::Save(StateWriter&) const {
  throw std::logic_error("this role has no standby, and so no state to hand over");
}

void Role::Restore(StateReader&, double) {
  throw std::logic_error("this role has no standby, and so no state to take over");
}

// --- sim/failsafe.hpp ------------------------------------------------------------------------

void InputHealth::Save(StateWriter& w) const {
  w.Tag("input_health");
  w.Put(healthy_);
  w.Put(run_);
  w.Put(last_seq_);
  w.Put(last_refused_);
}

void InputHealth::Restore(StateReader& r) {
  r.Expect("input_health");
  r.Get(healthy_, "input_health healthy");
  r.Get(run_, "input_health run");
  r.Get(last_seq_, "input_health last_seq");
  r.Get(last_refused_, "input_health last_refused");
}

void FlightModeLadder::Save(StateWriter& w) const {
  w.Tag("ladder");
  state_.Save(w);
  vessel_.Save(w);
  estimate_.Save(w);
  w.Put(static_cast<std::uint8_t>(mode_));
  w.Put(diverged_);
  w.Put(armed_);
  w.Put(vessel_stale_since_s_);
}

void FlightModeLadder::Restore(StateReader& r, double clock_shift_s) {
  r.Expect("ladder");
  state_.Restore(r);
  vessel_.Restore(r);
  estimate_.Restore(r);
  mode_ = EnumOf<FlightMode>(r, "ladder mode", 4);
  r.Get(diverged_, "ladder diverged");
  r.Get(armed_, "ladder armed");
  r.Get(vessel_stale_since_s_, "ladder vessel_stale_since_s");
  if (vessel_stale_since_s_ >= 0.0) vessel_stale_since_s_ += clock_shift_s;
}

void DeckBound::Save(StateWriter& w) const {
  w.Tag("deck_bound");
  for (const Bucket& b : buckets_) w.Put(b);
  w.Put(known_);
  w.Put(last_t_s_);
  w.Put(last_);
}

void DeckBound::Restore(StateReader& r, double clock_shift_s) {
  r.Expect("deck_bound");
  Bucket read[kBuckets + 1];
  for (Bucket& b : read) r.Get(b, "deck_bound bucket");
  r.Get(known_, "deck_bound known");
  r.Get(last_t_s_, "deck_bound last_t_s");
  r.Get(last_, "deck_bound last");
  // Times on a steady clock or the run's (a year is 3.2e7 s), heaves of a deck.
  if (!std::isfinite(last_t_s_) || std::abs(last_t_s_) > 1e10) {
    throw StateError("deck_bound last_t_s = " + std::to_string(last_t_s_) + " (not a time)");
  }
  for (const Bucket& b : read) {
    if (!std::isfinite(b.lo) || !std::isfinite(b.hi) || !std::isfinite(b.w_max)) {
      throw StateError("deck_bound: a bucket's heave is not finite");
    }
  }  // Whole buckets, each to the slot of its new index.
  const auto shift = static_cast<std::int64_t>(std::llround(clock_shift_s / width_s_));
  for (Bucket& b : buckets_) b = Bucket{};
  for (const Bucket& b : read) {
    if (b.index < 0 || b.index + shift < 0) continue;
    Bucket moved = b;
    moved.index += shift;
    buckets_[moved.index % (kBuckets + 1)] = moved;
  }
  last_t_s_ += static_cast<double>(shift) * width_s_;
}

// --- sim/deck_window.hpp, sim/landing.hpp, sim/over_deck.hpp ---------------------------------

void DeckWindow::Save(StateWriter& w) const {
  w.Tag("deck_window");
  w.Put(static_cast<std::uint64_t>(predictors_.size()));
  for (const auto& p : predictors_) p.Save(w);
  for (const auto& p : paths_) w.Put(p);
  for (const auto& e : errors_) w.Put(e);
  w.Put(path_start_s_);
  w.Put(samples_seen_);
}

void DeckWindow::Restore(StateReader& r) {
  r.Expect("deck_window");
  const auto n = r.Get<std::uint64_t>("deck_window predictors");
  if (n != predictors_.size()) {
    throw StateError("deck_window: " + std::to_string(n) + " predictors, this scenario has " +
                     std::to_string(predictors_.size()));
  }
  for (auto& p : predictors_) {
    p.Restore(r);
    // Its next sample within the run (a time far before it would be sampled up to now).
    if (p.next_sample_s() < -horizon_s_ - p.params().sample_dt_s ||
        p.next_sample_s() > 2.0 * horizon_s_ + p.params().sample_dt_s) {
      throw StateError("deck_window: a predictor samples next at " +
                       std::to_string(p.next_sample_s()) + " s, outside the run's 0-" +
                       std::to_string(horizon_s_) + " s");
    }
  }
  for (auto& p : paths_) r.Get(p, "deck_window path");
  for (auto& e : errors_) r.Get(e, "deck_window error");
  r.Get(path_start_s_, "deck_window path_start_s");
  r.Get(samples_seen_, "deck_window samples_seen");
  // With a forecast, every channel's path and error run over the same steps (Refresh); the
  // forecast reads them all where the first has one.
  if (ready()) {
    const std::size_t n = static_cast<std::size_t>(path_steps_) + 1;
    for (int c = 0; c < kChannels; ++c) {
      if (paths_[c].size() != n || errors_[c].size() != n) {
        throw StateError("deck_window: channel " + std::to_string(c) + " has a path of " +
                         std::to_string(paths_[c].size()) + " and an error of " +
                         std::to_string(errors_[c].size()) + " values, this scenario's window " +
                         std::to_string(n));
      }
    }
  }
}

void LandingGuidance::Save(StateWriter& w) const {
  w.Tag("landing");
  w.Put(window_.has_value());
  if (window_) window_->Save(w);
  w.Put(final_t0_s_);
  w.Put(static_cast<std::uint8_t>(phase_));
  w.Put(descent_t0_s_);
  w.Put(next_descent_s_);
  w.Put(climbing_);
  w.Put(climb_t0_s_);
  w.Put(climb_z0_m_);
  w.Put(climb_T_s_);
  w.Put(wave_offs_);
  w.Put(descents_);
}

void LandingGuidance::Restore(StateReader& r) {
  r.Expect("landing");
  if (r.Get<bool>("landing window") != window_.has_value()) {
    throw StateError("landing window: the state and this scenario differ in landing.window");
  }
  if (window_) window_->Restore(r);
  r.Get(final_t0_s_, "landing final_t0_s");
  phase_ = EnumOf<LandingPhase>(r, "landing phase", kLandingPhases);
  r.Get(descent_t0_s_, "landing descent_t0_s");
  r.Get(next_descent_s_, "landing next_descent_s");
  r.Get(climbing_, "landing climbing");
  r.Get(climb_t0_s_, "landing climb_t0_s");
  r.Get(climb_z0_m_, "landing climb_z0_m");
  r.Get(climb_T_s_, "landing climb_T_s");
  r.Get(wave_offs_, "landing wave_offs");
  r.Get(descents_, "landing descents");
}

void OverDeck::Save(StateWriter& w) const {
  w.Tag("over_deck");
  w.Put(started_);
  w.Put(t_s_);
  for (int i = 0; i < 2; ++i) {
    w.Put(x_[i]);
    w.Put(xd_[i]);
    w.Put(xdd_[i]);
    w.Put(z_[i]);
    w.Put(dhat_[i]);
    w.Put(tilt_[i]);
    w.Put(damping_[i]);
  }
  w.Put(thrust_N_);
}

void OverDeck::Restore(StateReader& r) {
  r.Expect("over_deck");
  r.Get(started_, "over_deck started");
  r.Get(t_s_, "over_deck t_s");
  for (int i = 0; i < 2; ++i) {
    r.Get(x_[i], "over_deck x");
    r.Get(xd_[i], "over_deck xd");
    r.Get(xdd_[i], "over_deck xdd");
    r.Get(z_[i], "over_deck z");
    r.Get(dhat_[i], "over_deck dhat");
    r.Get(tilt_[i], "over_deck tilt");
    r.Get(damping_[i], "over_deck damping");
  }
  r.Get(thrust_N_, "over_deck thrust_N");
}

// --- the roles -------------------------------------------------------------------------------

void VesselMotionRole::Save(StateWriter& w) const {
  w.Tag("vessel_motion");
  w.Put(last_k_);
}

void VesselMotionRole::Restore(StateReader& r, double) {
  r.Expect("vessel_motion");
  const auto k = r.Get<std::int64_t>("vessel_motion step");
  if (k < -1 || k > ControlSteps(p_.sim)) {
    throw StateError("vessel_motion step = " + std::to_string(k) + " (the horizon is step " +
                     std::to_string(ControlSteps(p_.sim)) + ")");
  }
  Reset();
  StepSamples none, out;
  for (std::int64_t j = 0; j <= k; ++j) Step(j, none, out);
}

void ObserverRole::Save(StateWriter& w) const {
  w.Tag("disturbance_observer");
  observer_.Save(w);
  w.Put(started_);
  w.Put(last_k_);
  w.Put(last_U0_);
  air_deck_.Save(w);
}

void ObserverRole::Restore(StateReader& r, double) {
  r.Expect("disturbance_observer");
  observer_.Restore(r);
  r.Get(started_, "disturbance_observer started");
  r.Get(last_k_, "disturbance_observer last_k");
  r.Get(last_U0_, "disturbance_observer last_U0");
  air_deck_.Restore(r);
}

void ControllerRole::Save(StateWriter& w) const {
  w.Tag("landing_controller");
  ladder_.Save(w);
  deck_.Save(w);
  w.Put(guidance_.has_value());
  if (guidance_) guidance_->Save(w);
  w.Put(over_deck_.has_value());
  if (over_deck_) over_deck_->Save(w);
  w.Put(last_good_Dhat_);
  w.Put(degraded_since_s_);
  w.Put(hold_floor_m_);
  w.Put(stats_.transitions);
  for (double t : stats_.time_in_mode_s) w.Put(t);
  w.Put(stats_.commands_not_finite);
  w.Put(stats_.diverged_at_step);
  w.Put(stats_.diverged_why);
  w.Put(stats_.descents);
  w.Put(stats_.wave_offs);
  w.Put(last_step_now_s_);
  w.Put(next_status_t_s_);
  w.Put(last_status_.has_value());
  if (last_status_) {
    w.Put(static_cast<std::uint8_t>(last_status_->first));
    w.Put(static_cast<std::uint8_t>(last_status_->second));
  }
  air_deck_.Save(w);
}

void ControllerRole::Restore(StateReader& r, double clock_shift_s) {
  r.Expect("landing_controller");
  ladder_.Restore(r, clock_shift_s);
  deck_.Restore(r, clock_shift_s);
  if (r.Get<bool>("landing") != guidance_.has_value()) {
    throw StateError("landing: the state and this scenario differ in landing.on");
  }
  if (guidance_) guidance_->Restore(r);
  if (r.Get<bool>("over_deck") != over_deck_.has_value()) {
    throw StateError("over_deck: the state and this scenario differ in landing.horizontal");
  }
  if (over_deck_) over_deck_->Restore(r);
  r.Get(last_good_Dhat_, "landing_controller last_good_Dhat");
  r.Get(degraded_since_s_, "landing_controller degraded_since_s");
  degraded_since_s_ += clock_shift_s;
  r.Get(hold_floor_m_, "landing_controller hold_floor_m");
  r.Get(stats_.transitions, "landing_controller transitions");
  for (double& t : stats_.time_in_mode_s) r.Get(t, "landing_controller time_in_mode_s");
  r.Get(stats_.commands_not_finite, "landing_controller commands_not_finite");
  r.Get(stats_.diverged_at_step, "landing_controller diverged_at_step");
  stats_.diverged_why = r.String("landing_controller diverged_why");
  r.Get(stats_.descents, "landing_controller descents");
  r.Get(stats_.wave_offs, "landing_controller wave_offs");
  r.Get(last_step_now_s_, "landing_controller last_step_now_s");
  if (last_step_now_s_ >= 0.0) last_step_now_s_ += clock_shift_s;
  r.Get(next_status_t_s_, "landing_controller next_status_t_s");
  last_status_.reset();
  if (r.Get<bool>("landing_controller last_status")) {
    const auto mode = EnumOf<FlightMode>(r, "landing_controller last_status mode", 4);
    const auto phase =
        EnumOf<LandingPhase>(r, "landing_controller last_status phase", kLandingPhases);
    last_status_.emplace(mode, phase);
  }
  air_deck_.Restore(r);
  last_transition_.reset();
  last_phase_transition_.reset();
}

}  // namespace shipland::sim
