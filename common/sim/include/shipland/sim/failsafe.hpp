// What the system does when its inputs stop being trustworthy: the envelope a sample must lie
// in to be used at all, the freshness each consumer asks of its inputs, the controller's
// flight-mode ladder (TRACKING, NO_ESTIMATE, HOLD_CLEAR, ABORT) and the deck bound it holds
// clear of. Pure: time comes in as seconds on the caller's clock, so every rule is tested
// exactly with an injected clock. Scenario key `failsafe:` (docs/failsafe.md).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "shipland/core/relative_model.hpp"
#include "shipland/core/state_io.hpp"
#include "shipland/core/types.hpp"
#include "shipland/sim/inline_text.hpp"

namespace shipland::sim {

// The physical envelope of the samples: a sample with a value outside it is refused by every
// reader before any computation sees it (dds/validation.hpp).
struct SampleEnvelope {
  double max_abs_position_m = 1.0e4;   // x, y of either vehicle
  double max_abs_altitude_m = 1.0e3;   // z1 of the quadrotor
  double max_abs_heave_m = 30.0;       // z2 of the vessel
  double max_abs_tilt_rad = 3.2;       // roll and pitch of the quadrotor (just over pi)
  double max_abs_deck_tilt_rad = 0.8;  // roll and pitch of the deck (46 deg: a ship capsizes)
  double max_abs_heading_rad = 1.0e4;  // unwrapped heading of either vehicle
  double max_abs_speed_mps = 100.0;    // every linear velocity
  double max_abs_rate_radps = 50.0;    // every angular rate
  double max_abs_accel = 1.0e3;        // published accelerations (m/s^2, rad/s^2)
  double max_abs_estimate = 1.0e3;     // D_hat and z of the observer
  double max_abs_U0 = 1.0e6;           // the unsaturated command (26)
  // seq may run this many steps ahead of what the time since the reader's previous sample
  // (or since its start) allows, for jitter and lost samples of a best-effort link.
  std::int64_t seq_lead_steps = 50;
};

// The relative state the landing law may run in: outside it the loop has diverged and the
// controller goes to ABORT for the rest of the run.
struct RelativeEnvelope {
  double max_abs_altitude_m = 50.0;        // |z_e|
  double max_abs_tilt_error_rad = 1.2;     // |phi_e|, |theta_e|
  double max_abs_heading_error_rad = 6.3;  // |psi_e| (about 2 pi)
  double max_abs_climb_mps = 20.0;         // |dz_e|
  double max_abs_rate_error_radps = 20.0;  // |p_e|, |q_e|, |r_e|
};

struct FailsafeSettings {
  // QoS deadline of every per-step topic (realtime) and the default largest age a consumer
  // accepts: deadline_periods control periods, at least min_deadline_s.
  double deadline_periods = 10.0;
  double min_deadline_s = 0.05;
  // Largest age accepted per input; 0: the deadline.
  double state_max_age_s = 0.0;          // QuadrotorState at the controller
  double vessel_max_age_s = 0.0;         // VesselState at the controller
  double estimate_max_age_s = 0.0;       // DisturbanceEstimate at the controller
  double abort_after_s = 1.0;            // vessel state stale this long: ABORT
  int recover_samples = 50;              // consecutive fresh samples before an input counts again
  double estimate_decay_s = 1.0;         // NO_ESTIMATE: the last good D_hat goes to zero over this
  double hold_clearance_m = 1.0;         // HOLD_CLEAR: height above the deck bound
  double abort_height_m = 3.0;           // ABORT: height above the deck bound
  double hold_gain_per_s = 1.0;          // altitude gain k1 of the law in HOLD_CLEAR and ABORT
  double heave_margin_m = 0.1;           // added to the deck bound
  double heave_window_s = 20.0;          // recent heave kept for the bound
  double plant_command_timeout_s = 0.1;  // the vehicle's own failsafe (quadrotor_plant)
  SampleEnvelope envelope;
  RelativeEnvelope relative;
};

// The deadline of every per-step topic for a control period.
double StepDeadlineS(const FailsafeSettings& f, double control_dt_s);
// The largest age accepted for an input: its setting, or the deadline where that is 0.
double MaxAgeS(const FailsafeSettings& f, double setting_s, double control_dt_s);

enum class FlightMode : std::uint8_t { kTracking = 0, kNoEstimate = 1, kHoldClear = 2, kAbort = 3 };
const char* ToString(FlightMode m);

// Where the relative state leaves the envelope ("|psi_e| = 28.5 rad > 6.3"), or empty.
std::string OutsideEnvelope(const RelativeEnvelope& env, const core::RelativeState& rel);

// The highest the deck can have reached since its last fresh sample: the last heave plus the
// smaller of (largest recent heave rate x age) and the recent peak-to-peak heave, plus a margin.
class DeckBound {
 public:
  explicit DeckBound(const FailsafeSettings& f);
  void Add(double t_s, const core::VesselKinematics& v);
  bool known() const { return known_; }
  double HighestHeave(double t_s) const;
  // The deck the law holds clear of: heave at the bound, no heave or yaw motion, the last
  // heading (the heading is held).
  core::VesselKinematics HeldDeck(double t_s) const;
  // The recent heave (sim/role_state.cpp); clock_shift_s moves its times (the caller's clock)
  // to the restoring process's, by whole buckets.
  void Save(core::StateWriter& w) const;
  void Restore(core::StateReader& r, double clock_shift_s);

 private:
  // The recent heave in kBuckets buckets of heave_window_s / kBuckets: fixed storage, so a
  // step allocates nothing.
  static constexpr int kBuckets = 32;
  struct Bucket {
    std::int64_t index = -1;
    double lo = 0.0, hi = 0.0, w_max = 0.0;
  };
  FailsafeSettings f_;
  double width_s_;
  Bucket buckets_[kBuckets + 1];
  bool known_ = false;
  double last_t_s_ = 0.0;
  core::VesselKinematics last_;
};

// The freshness of one input as the ladder sees it at one evaluation.
struct InputView {
  bool heard = false;
  double age_s = 0.0;            // now minus the newest valid sample's publish time
  std::int64_t newest_seq = -1;  // of the newest valid sample
  std::uint64_t refused = 0;     // samples refused so far (all reasons)
};

// One input's health with hysteresis: unhealthy as soon as it is stale, healthy again only
// after recover_samples consecutive fresh samples with no refusal among them (counted once
// per evaluation that sees a newer sample).
class InputHealth {
 public:
  InputHealth(double max_age_s, int recover_samples)
      : max_age_s_(max_age_s), recover_(recover_samples) {}
  // True when healthy after this view.
  bool Update(const InputView& v);
  bool healthy() const { return healthy_; }
  bool fresh(const InputView& v) const { return v.heard && v.age_s <= max_age_s_; }
  double max_age_s() const { return max_age_s_; }
  // What it counted (sim/role_state.cpp).
  void Save(core::StateWriter& w) const;
  void Restore(core::StateReader& r);

 private:
  double max_age_s_;
  int recover_;
  bool healthy_ = true;
  std::int64_t run_ = 0;
  std::int64_t last_seq_ = -1;
  std::uint64_t last_refused_ = 0;
};

struct ModeTransition {
  double t_s = 0.0;
  FlightMode from = FlightMode::kTracking;
  FlightMode to = FlightMode::kTracking;
  InlineText cause;       // held inline: a transition in the step allocates nothing
  bool diverged = false;  // the relative state left the envelope (FlightModeLadder::Diverged)
};

// The controller's failsafe ladder. Worse modes are entered at once; better ones only after
// every input they need is healthy again (InputHealth). Divergence latches ABORT.
class FlightModeLadder {
 public:
  FlightModeLadder(const FailsafeSettings& f, double control_dt_s);
  struct Views {
    InputView state, vessel, estimate;
  };
  // Evaluates at now_s; returns the transition if the mode changed.
  std::optional<ModeTransition> Update(double now_s, const Views& v);
  // The views of a realtime evaluation as the ladder is to judge them. Until every input has
  // been fresh at once the loop is still catching up with its start (which the startup timeout
  // watches, not the ladder): every age counts as 0 until then, and the ladder is armed from
  // the first evaluation where all three are fresh. An input whose writer has published the
  // last step (newest_seq >= last_step) is done, not stale: its age counts as 0.
  Views Judge(Views v, std::int64_t last_step);
  bool fresh(const Views& v) const {
    return state_.fresh(v.state) && vessel_.fresh(v.vessel) && estimate_.fresh(v.estimate);
  }
  // The relative state left the envelope: ABORT for the rest of the run.
  std::optional<ModeTransition> Diverged(double now_s, const std::string& why);
  FlightMode mode() const { return mode_; }
  const InputHealth& vessel_health() const { return vessel_; }
  // The mode and the inputs' health (sim/role_state.cpp); clock_shift_s moves the time the
  // vessel state went stale (on the caller's clock) to the restoring process's.
  void Save(core::StateWriter& w) const;
  void Restore(core::StateReader& r, double clock_shift_s);

 private:
  FailsafeSettings f_;
  InputHealth state_, vessel_, estimate_;
  FlightMode mode_ = FlightMode::kTracking;
  bool diverged_ = false;
  bool armed_ = false;
  double vessel_stale_since_s_ = -1.0;
};

// The factor the last good D_hat is multiplied by, stale_for_s after the estimate went stale:
// 1 down to 0 linearly over estimate_decay_s.
double EstimateDecay(const FailsafeSettings& f, double stale_for_s);

}  // namespace shipland::sim
