// landing_controller's role (sim/role.hpp): the law inside the failsafe ladder, the landing's
// phases and deck window, the loop over the deck.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "shipland/core/controller.hpp"
#include "shipland/sim/air_deck.hpp"
#include "shipland/sim/failsafe.hpp"
#include "shipland/sim/landing.hpp"
#include "shipland/sim/over_deck.hpp"
#include "shipland/sim/role.hpp"

namespace shipland::sim {

// landing_controller: the backstepping law (16)-(27) with saturation (10), inside the failsafe
// ladder (sim/failsafe.hpp).
class ControllerRole final : public Role {
 public:
  explicit ControllerRole(const Scenario& s);
  explicit ControllerRole(ControllerRoleParams params);
  // Step k: the command from the states and the estimate of step k, every input fresh. The
  // transition it caused, if any, is last_transition().
  bool Step(std::int64_t k, const StepSamples& in, StepSamples& out) override;
  const std::optional<ModeTransition>& last_transition() const { return last_transition_; }
  // Realtime: on the newest state (the trigger) with the newest vessel state and the estimate
  // of the step before it (else the newest); with none (in.k < 0), the ladder alone (Watch).
  // The command and, where StatusDue, its LandingStatus; none that is not finite.
  bool StepLive(const LiveSamples& in, LiveOut& out) override;
  // The last step's mode and landing-phase transitions (the figures landing_phase and
  // wave_offs), and the first command that was not finite.
  void Report(RoleReport& report) override;
  // "the loop diverged at step N: why", or empty.
  std::string Failure() const override;
  // The landing phase's change at the last Step, if any (landing: only).
  const std::optional<PhaseTransition>& last_phase_transition() const {
    return last_phase_transition_;
  }

  // What one step sees: the state to answer, the newest valid vessel state and estimate, and
  // how fresh each input is at now_s (on the clock the views were measured on).
  struct Inputs {
    double now_s = 0.0;
    FlightModeLadder::Views views;
    const QuadrotorSample* q = nullptr;              // required
    const core::VesselKinematics* vessel = nullptr;  // the newest valid; required
    bool vessel_new = false;                         // a sample not seen by an earlier step
    // The estimate of the step before q's (completed with q's e2), else the newest valid one
    // (its own D_hat, older), or none.
    const EstimateSample* estimate = nullptr;
    // The newest valid vessel state whole (its position and velocity), for the loop over the
    // deck (landing.horizontal); required there.
    const core::VesselState* vessel_state = nullptr;
    // The newest valid vessel sample's deck attitude, for the deck forecast (landing.window);
    // required there.
    const core::DeckAttitude* deck = nullptr;
  };
  // The D_hat a state is answered with: the prediction of the estimate of step q.k - 1
  // completed with q's e2 against vessel v (core/observer.hpp), an older estimate's own D_hat,
  // or zero (the observer's start, D_hat(0) = 0) where there is none.
  core::Vec4 EstimateFor(const QuadrotorSample& q, const core::VesselKinematics& v,
                         const EstimateSample* e) const;
  // One step of the controller with its failsafes: the ladder is updated from the views, the
  // law runs in its mode (StepInMode; in NO_ESTIMATE and worse with the last good D_hat
  // decayed), and a relative state outside failsafe.relative_envelope latches ABORT. With every
  // input fresh it is Step(*q, *vessel, *Dhat) exactly. The transition, if any, is in *transition.
  CommandSample Step(const Inputs& in, std::optional<ModeTransition>* transition);
  FlightMode mode() const { return ladder_.mode(); }
  // Realtime: whether the LandingStatus of out, the command just made by Step, is published
  // (timing.status_rate_hz): always without a rate; with one, the first command at or after
  // each period's start, every command whose flight mode or landing phase differs from the
  // last status's, and the command of the last step, so that the recording holds every
  // transition at its step and ends at the horizon.
  bool StatusDue(const CommandSample& out);
  // What the role did over a run, for the final ComponentStatus and `shipland sim`'s summary.
  struct Stats {
    std::int64_t transitions = 0;
    double time_in_mode_s[4] = {0, 0, 0, 0};  // by FlightMode, between evaluations' clock times
    std::int64_t commands_not_finite = 0;     // CommandSample::finite() false
    std::int64_t diverged_at_step = -1;       // the step that left the envelope, or -1
    std::string diverged_why;
    std::int64_t descents = 0, wave_offs = 0;  // landing:
  };
  const Stats& stats() const { return stats_; }
  // The figures of stats() as the components report them (name with unit, value).
  std::vector<std::pair<std::string, double>> Figures() const override;
  // The ladder back at TRACKING, nothing known of the deck.
  void Reset() override;
  // Fresh views of step k's inputs, for a composition where nothing is ever stale (the
  // simulator, lockstep).
  static FlightModeLadder::Views FreshViews(std::int64_t k);
  // The law's reference at t_s: controller.e1d, its relative altitude the landing's descent
  // (with its derivatives) where the scenario has one (docs/modelling.md L1).
  core::Reference ReferenceAt(double t_s) const;
  CommandSample Step(std::int64_t k, const core::RelativeState& rel, const core::QuadrotorState& x1,
                     const core::Vec4& Dhat) const;
  // The same from the two vehicles' samples: the relative model (7)-(9) first.
  CommandSample Step(const QuadrotorSample& q, const core::VesselKinematics& v,
                     const core::Vec4& Dhat) const;
  // The law in a mode of the failsafe ladder. TRACKING and NO_ESTIMATE are Step (the caller
  // decays D_hat in NO_ESTIMATE); HOLD_CLEAR and ABORT hold the quadrotor level at height_m
  // above held_deck (DeckBound::HeldDeck; by default failsafe.hold_clearance_m or
  // abort_height_m), with the altitude gain failsafe.hold_gain_per_s, heading held.
  CommandSample StepInMode(FlightMode mode, const QuadrotorSample& q,
                           const core::VesselKinematics& v, const core::Vec4& Dhat,
                           std::optional<double> height_m = std::nullopt) const;
  // The ladder, the landing's phase machine and deck window, the loop over the deck, the deck
  // bound, the held estimate and the stats (the law itself has no state).
  void Save(core::StateWriter& w) const override;
  void Restore(core::StateReader& r, double clock_shift_s) override;

 private:
  // The ladder alone, when there is no state to answer (the plant is silent).
  std::optional<ModeTransition> Watch(double now_s, const FlightModeLadder::Views& views);
  // Realtime: the views of an evaluation as the ladder judges them (FlightModeLadder::Judge
  // with the scenario's last step).
  FlightModeLadder::Views Judge(const FlightModeLadder::Views& raw);
  ControllerRoleParams p_;
  AirDeck air_deck_;  // vessel.estimator
  core::BacksteppingController controller_;
  core::BacksteppingController hold_controller_;
  std::optional<LandingGuidance> guidance_;  // landing: the phases and their reference
  std::optional<PhaseTransition> last_phase_transition_;
  std::optional<OverDeck> over_deck_;  // landing.horizontal: the roll and pitch references
  FlightModeLadder ladder_;
  DeckBound deck_;
  core::Vec4 last_good_Dhat_ = core::Vec4::Zero();
  double degraded_since_s_ = 0.0;
  // HOLD_CLEAR and ABORT never descend: the altitude (absolute) at which the hold began.
  double hold_floor_m_ = 0.0;
  Stats stats_;
  double last_step_now_s_ = -1.0;
  std::optional<ModeTransition> last_transition_;
  // StatusDue: the next period's start, and what the last published status said.
  double next_status_t_s_ = 0.0;
  std::optional<std::pair<FlightMode, LandingPhase>> last_status_;
  // Report's bookkeeping: what the last step did that is not told yet, and its state.
  std::int64_t last_vessel_k_ = -1;  // StepLive: the vessel sample of the last state answered
  bool told_transition_ = true, told_phase_ = true, told_not_finite_ = false;
  std::int64_t told_k_ = -1;  // the last step's state, or -1 for a Watch
  double told_t_s_ = 0.0;
  void Stepped(const QuadrotorSample* q);
  void Count(const std::optional<ModeTransition>& t, const QuadrotorSample* q);
  // Adds the time since the previous evaluation (Step or Watch) to the mode it was in.
  void CountTime(double now_s);
};

// The true lumped disturbance (12) of a command, from the two vehicles' truth at t_k, which
// only a simulator knows; *d_out, where given, receives d of (8).
core::Vec4 TrueLumpedDisturbance(const Scenario& s, const core::Vec3& eta1_rad,
                                 const core::QuadrotorDisturbanceTerms& quad_truth,
                                 const core::VesselDisturbanceTerms& vessel_truth,
                                 const core::ControlOutput& control, core::Vec4* d_out);
// The true horizontal disturbance acceleration in E [x, y] (m/s^2): the horizontal part of
// R(eta1) d_f / m1, what the loop over the deck observes (docs/modelling.md L6a).
std::array<double, 2> TrueHorizontalDisturbance(const Scenario& s, const core::Vec3& eta1_rad,
                                                const core::QuadrotorDisturbanceTerms& quad_truth);

}  // namespace shipland::sim
