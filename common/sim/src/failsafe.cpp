#include "shipland/sim/failsafe.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace shipland::sim {

namespace {
std::string Exceeds(const char* what, double value, double limit, const char* unit) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "|%s| = %.4g %s > %.4g", what, std::abs(value), unit, limit);
  return buf;
}
}  // namespace

double StepDeadlineS(const FailsafeSettings& f, double control_dt_s) {
  return std::max(f.deadline_periods * control_dt_s, f.min_deadline_s);
}

double MaxAgeS(const FailsafeSettings& f, double setting_s, double control_dt_s) {
  return setting_s > 0.0 ? setting_s : StepDeadlineS(f, control_dt_s);
}

const char* ToString(FlightMode m) {
  switch (m) {
    case FlightMode::kTracking:
      return "TRACKING";
    case FlightMode::kNoEstimate:
      return "NO_ESTIMATE";
    case FlightMode::kHoldClear:
      return "HOLD_CLEAR";
    case FlightMode::kAbort:
      return "ABORT";
  }
  return "UNKNOWN";
}

std::string OutsideEnvelope(const RelativeEnvelope& env, const core::RelativeState& rel) {
  const core::Vec4& e1 = rel.e1;
  const core::Vec4& e2 = rel.e2;
  if (!e1.allFinite() || !e2.allFinite()) return "the relative state is not finite";
  if (std::abs(e1[0]) > env.max_abs_altitude_m)
    return Exceeds("z_e", e1[0], env.max_abs_altitude_m, "m");
  if (std::abs(e1[1]) > env.max_abs_tilt_error_rad)
    return Exceeds("phi_e", e1[1], env.max_abs_tilt_error_rad, "rad");
  if (std::abs(e1[2]) > env.max_abs_tilt_error_rad)
    return Exceeds("theta_e", e1[2], env.max_abs_tilt_error_rad, "rad");
  if (std::abs(e1[3]) > env.max_abs_heading_error_rad)
    return Exceeds("psi_e", e1[3], env.max_abs_heading_error_rad, "rad");
  if (std::abs(e2[0]) > env.max_abs_climb_mps)
    return Exceeds("dz_e", e2[0], env.max_abs_climb_mps, "m/s");
  static const char* kRates[3] = {"p_e", "q_e", "r_e"};
  for (int i = 1; i < 4; ++i) {
    if (std::abs(e2[i]) > env.max_abs_rate_error_radps)
      return Exceeds(kRates[i - 1], e2[i], env.max_abs_rate_error_radps, "rad/s");
  }
  return {};
}

// --- DeckBound -------------------------------------------------------------------------------

DeckBound::DeckBound(const FailsafeSettings& f) : f_(f), width_s_(f.heave_window_s / kBuckets) {}

void DeckBound::Add(double t_s, const core::VesselKinematics& v) {
  const auto index = static_cast<std::int64_t>(std::floor(t_s / width_s_));
  Bucket& b = buckets_[((index % (kBuckets + 1)) + (kBuckets + 1)) % (kBuckets + 1)];
  if (b.index != index) b = Bucket{index, v.z2_m, v.z2_m, 0.0};
  b.lo = std::min(b.lo, v.z2_m);
  b.hi = std::max(b.hi, v.z2_m);
  b.w_max = std::max(b.w_max, std::abs(v.w2_mps));
  known_ = true;
  last_t_s_ = t_s;
  last_ = v;
}

double DeckBound::HighestHeave(double t_s) const {
  if (!known_) return 0.0;
  const auto newest = static_cast<std::int64_t>(std::floor(last_t_s_ / width_s_));
  double lo = last_.z2_m, hi = last_.z2_m, w_max = std::abs(last_.w2_mps);
  for (const Bucket& b : buckets_) {
    if (b.index < 0 || b.index < newest - kBuckets || b.index > newest) continue;
    lo = std::min(lo, b.lo);
    hi = std::max(hi, b.hi);
    w_max = std::max(w_max, b.w_max);
  }
  const double age = std::max(0.0, t_s - last_t_s_);
  return last_.z2_m + std::min(w_max * age, hi - lo) + f_.heave_margin_m;
}

core::VesselKinematics DeckBound::HeldDeck(double t_s) const {
  core::VesselKinematics v;
  v.z2_m = HighestHeave(t_s);
  v.psi2_rad = last_.psi2_rad;
  return v;  // w2, r2 and both accelerations zero: the deck is held still
}

// --- InputHealth -----------------------------------------------------------------------------

bool InputHealth::Update(const InputView& v) {
  const bool refused_now = v.refused != last_refused_;
  last_refused_ = v.refused;
  if (!fresh(v) || refused_now) {
    if (!fresh(v)) healthy_ = false;
    run_ = 0;
    last_seq_ = v.newest_seq;
    return healthy_;
  }
  // One per evaluation that sees a newer sample: a writer that jumps ahead after a stall
  // (a burst of seq at once) does not recover by that alone.
  if (v.newest_seq > last_seq_) {
    ++run_;
    last_seq_ = v.newest_seq;
  }
  if (!healthy_ && run_ >= recover_) healthy_ = true;
  return healthy_;
}

// --- FlightModeLadder ------------------------------------------------------------------------

FlightModeLadder::FlightModeLadder(const FailsafeSettings& f, double dt)
    : f_(f),
      state_(MaxAgeS(f, f.state_max_age_s, dt), f.recover_samples),
      vessel_(MaxAgeS(f, f.vessel_max_age_s, dt), f.recover_samples),
      estimate_(MaxAgeS(f, f.estimate_max_age_s, dt), f.recover_samples) {}

std::optional<ModeTransition> FlightModeLadder::Update(double now_s, const Views& v) {
  const bool vessel_was = vessel_.healthy();
  state_.Update(v.state);
  vessel_.Update(v.vessel);
  estimate_.Update(v.estimate);
  if (vessel_was && !vessel_.healthy()) vessel_stale_since_s_ = now_s;

  if (diverged_) return std::nullopt;
  FlightMode target = FlightMode::kTracking;
  const bool vessel_long = !vessel_.healthy() && now_s - vessel_stale_since_s_ >= f_.abort_after_s;
  if (!state_.healthy() || vessel_long) {
    target = FlightMode::kAbort;
  } else if (!vessel_.healthy()) {
    target = FlightMode::kHoldClear;
  } else if (!estimate_.healthy()) {
    target = FlightMode::kNoEstimate;
  }
  if (target == mode_) return std::nullopt;  // the common case: nothing formatted
  char buf[200];
  auto stale = [&](const char* topic, const InputView& in, const InputHealth& h) {
    if (!h.fresh(in)) {
      std::snprintf(buf, sizeof(buf), "%s stale: age %.3f s > %.3f s", topic, in.age_s,
                    h.max_age_s());
    } else {
      std::snprintf(buf, sizeof(buf), "%s not yet %d consecutive fresh samples", topic,
                    f_.recover_samples);
    }
    return InlineText(buf);
  };
  InlineText cause = "every input fresh again";
  if (!state_.healthy()) {
    cause = stale("QuadrotorState", v.state, state_);
  } else if (vessel_long) {
    std::snprintf(buf, sizeof(buf), "VesselState stale for %.3f s >= abort_after_s %.3f s",
                  now_s - vessel_stale_since_s_, f_.abort_after_s);
    cause = buf;
  } else if (!vessel_.healthy()) {
    cause = stale("VesselState", v.vessel, vessel_);
  } else if (!estimate_.healthy()) {
    cause = stale("DisturbanceEstimate", v.estimate, estimate_);
  }
  ModeTransition t{now_s, mode_, target, cause};
  mode_ = target;
  return t;
}

FlightModeLadder::Views FlightModeLadder::Judge(Views v, std::int64_t last_step) {
  for (InputView* in : {&v.state, &v.vessel, &v.estimate}) {
    if (in->newest_seq >= last_step) in->age_s = 0.0;
  }
  if (!armed_) armed_ = fresh(v);
  // Not yet armed, nothing is judged: an input not heard yet (the estimate, before the
  // controller's first command reached the observer) is no more stale than an old one.
  if (!armed_) {
    for (InputView* in : {&v.state, &v.vessel, &v.estimate}) {
      in->age_s = 0.0;
      in->heard = true;
    }
  }
  return v;
}

std::optional<ModeTransition> FlightModeLadder::Diverged(double now_s, const std::string& why) {
  if (diverged_) return std::nullopt;
  diverged_ = true;
  ModeTransition t{now_s, mode_, FlightMode::kAbort, "diverged: ", true};
  t.cause += why;
  mode_ = FlightMode::kAbort;
  return t;
}

double EstimateDecay(const FailsafeSettings& f, double stale_for_s) {
  if (f.estimate_decay_s <= 0.0) return 0.0;
  return std::clamp(1.0 - stale_for_s / f.estimate_decay_s, 0.0, 1.0);
}

}  // namespace shipland::sim
