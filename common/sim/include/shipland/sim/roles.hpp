// The four roles of the landing system, each one definition of what its component does in a
// step. `shipland sim` composes them in one process (sim/simulator.hpp); each component
// process binds the same role to DDS readers and writers (components/). Which role reads and
// writes which topic is declared once, in sim/topology.hpp.
//
// A role's constructor throws core::ParameterError for parameters it cannot run with, naming
// the parameter, the value and what is allowed. A role owns its state and parameters, takes the
// inputs of step k as core types and returns its outputs of step k. It reads no clock and knows no
// middleware: time comes in as the step number, from which every role derives the same simulated
// times (StepTime, PlantTime).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "shipland/core/controller.hpp"
#include "shipland/core/observer.hpp"
#include "shipland/core/plant.hpp"
#include "shipland/core/relative_model.hpp"
#include "shipland/sim/failsafe.hpp"
#include "shipland/sim/landing.hpp"
#include "shipland/sim/over_deck.hpp"
#include "shipland/sim/scenario.hpp"

namespace shipland::sim {

// s, once its step settings (from which every role derives its times) are checked; throws
// core::ParameterError (the core checks its own parameters).
const Scenario& Checked(const Scenario& s);

// Hover: U = [g, 0, 0, 0], what the plant holds before any command (realtime start).
core::Vec4 HoverU(const Scenario& s);

// Simulated time of control step k, and of plant sub-step j of control step k.
double StepTime(const Scenario& s, std::int64_t k);
double PlantTime(const Scenario& s, std::int64_t k, int j);

// What the vessel role gives for step k (the VesselState and VesselTruth samples).
struct VesselSample {
  std::int64_t k = 0;
  double t_s = 0.0;
  core::VesselState state;
  core::VesselKinematics kinematics;
  core::DeckAttitude deck;             // level for the paper's vessel
  core::VesselDisturbanceTerms truth;  // simulation truth: the terms behind the motion
  core::DeckSensorError sensor_error;  // simulation truth: measured less true (vessel.sensor)
};

// The vessel as it was, not as its deck sensor measured it (the sample less its sensor error).
VesselSample TrueVessel(const VesselSample& measured);

// A touchdown as the plant records it, once (quadrotor.gear): the quadrotor at the last plant
// instant before its gear met the deck, and the deck then (docs/modelling.md L4).
struct TouchdownSample {
  std::int64_t k = 0;            // the step whose state is the first with the gear on the deck
  double t_s = 0.0;              // the last plant instant before contact
  double sink_speed_mps = 0.0;   // vertical closing speed with the deck point under the quadrotor
  double miss_distance_m = 0.0;  // horizontal, from the landing point (landing.point_m)
  double deck_roll_rad = 0.0, deck_pitch_rad = 0.0, deck_heave_rate_mps = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0;  // the quadrotor's
  std::string outside;  // the first of landing.limits it exceeds ("sink_speed_mps 0.62 > 0.5")
  bool within_limits() const { return outside.empty(); }
};
// The first of the limits a touchdown exceeds, as "name value > limit", or empty.
std::string OutsideLimits(const TouchdownLimits& limits, const TouchdownSample& t);

// The landing point (landing.point_m in B2) in E, on the deck of vessel v as it was.
core::Vec3 LandingPointOf(const Scenario& s, const core::VesselState& v,
                          const core::DeckAttitude& deck);

// The deck of a vessel sample (as it was, not as measured), for the plant's gear.
core::DeckTrack DeckTrackOf(const VesselSample& truth);

// QuadrotorSample.command_k before the plant has held any command (hover).
inline constexpr std::int64_t kNoCommand = -1;

// What the plant role gives for step k (the QuadrotorState and QuadrotorTruth samples).
struct QuadrotorSample {
  std::int64_t k = 0;
  double t_s = 0.0;
  core::QuadrotorState state;
  core::QuadrotorDisturbanceTerms truth;  // at t_k, with the noise held from t_k
  std::int64_t command_k = kNoCommand;    // the command held over the step that led here
  bool autopilot_hold = false;            // the vehicle's own failsafe held it over that step
  bool on_deck = false;  // the gear has touched the deck: the motors are off (quadrotor.gear)
  std::optional<TouchdownSample> touchdown;  // in the sample of the step it happened only
};

// What the observer role gives for step k (the DisturbanceEstimate sample): the estimate of
// step k, and the estimate of step k + 1 less its feedthrough term under the command of step k
// (core/observer.hpp), which the controller completes with e2 of step k + 1.
struct EstimateSample {
  std::int64_t k = 0;
  double t_s = 0.0;
  core::Vec4 Dhat = core::Vec4::Zero();
  core::Vec4 z = core::Vec4::Zero();
  core::ObserverPrediction next;
  std::int64_t next_command_k = kNoCommand;  // the command next assumes held over k -> k + 1
};

// What the controller role gives for step k (the ControlCommand and LandingStatus samples).
struct CommandSample {
  std::int64_t k = 0;
  double t_s = 0.0;
  core::ControlOutput control;  // computed at t_k, held until t_k+1
  core::QuadrotorInput input;   // the same command as thrust and torques (docs/modelling.md M5)
  core::Vec4 e1 = core::Vec4::Zero();
  core::Vec4 e2 = core::Vec4::Zero();
  core::Vec4 Dhat = core::Vec4::Zero();      // the estimate the law used
  std::int64_t estimate_k = kNoCommand;      // the EstimateSample it came from, or none
  bool within_touchdown_band = false;        // |z_e| < kTouchdownBand_m
  FlightMode mode = FlightMode::kTracking;   // the failsafe ladder's (sim/failsafe.hpp)
  LandingPhase phase = LandingPhase::kNone;  // the landing's (sim/landing.hpp)
  // landing.window: the forecast deck a final descent begun at t_s would touch down on.
  DeckForecast forecast;
  std::string outside_envelope;  // where rel left failsafe.relative_envelope, or empty
  // U, U0, the thrust and the torques are all finite: a command that is not is never applied
  // (the vehicle keeps what it holds) and is counted (ControllerRole::Stats).
  bool finite() const;
};
inline constexpr double kTouchdownBand_m = 0.05;

// The samples of one step by topic: what the roles write at step k, and what one role's step
// reads (sim/topology.hpp says which, and at which lag).
struct StepSamples {
  std::optional<VesselSample> vessel;        // VesselState, VesselTruth
  std::optional<QuadrotorSample> quadrotor;  // QuadrotorState, QuadrotorTruth
  std::optional<EstimateSample> estimate;    // DisturbanceEstimate
  std::optional<CommandSample> command;      // ControlCommand, LandingStatus
};
// Copies the sample of a per-step topic (its slot) from `from` to `to`; false for a topic
// without a slot.
bool CopyTopic(const char* topic, const StepSamples& from, StepSamples& to);
// The same by slot, found once (SlotOf), for a loop that copies every step.
enum class StepSlot { kVessel, kQuadrotor, kEstimate, kCommand, kNone };
StepSlot SlotOf(const char* topic);
bool CopySlot(StepSlot slot, const StepSamples& from, StepSamples& to);

// The entry point every role has: step k of a composition where nothing is ever stale (the
// simulator; a lockstep run). `shipland sim` composes the roles from the topology with it
// (Simulator), and each lockstep process runs its role's Step on the samples it received, so
// the two are one computation.
class Role {
 public:
  virtual ~Role() = default;
  virtual void Reset() = 0;
  // Step k from in, which holds each input the topology declares for the role, at step
  // k - lag (the command of step k - 1; none at step 0); writes the role's outputs of step k
  // into out. False where it has none (a replayed stream without a sample for step k).
  virtual bool Step(std::int64_t k, const StepSamples& in, StepSamples& out) = 0;
  // Why Step gave nothing for step k, for the error message.
  virtual std::string NoOutput(std::int64_t k) const;
  // The role's state after its last Step, for a restarted process that rejoins as the standby
  // (docs/standby.md): Restore of the state saved after step n makes Step(n + 1, ...) give
  // what the saved role's would (bit for bit: values keep their bytes). clock_shift_s is the
  // restoring process's steady clock less the saving one's: realtime times kept on that clock
  // move by it (0 in lockstep, where every time is simulated). Throws core::StateError for a
  // state that does not parse; std::logic_error for a role without a standby (the plant).
  virtual void Save(core::StateWriter& w) const;
  virtual void Restore(core::StateReader& r, double clock_shift_s);
};

// A recorded motion stream in place of the vessel model (a recording or a CSV log).
class VesselStream {
 public:
  virtual ~VesselStream() = default;
  // The vessel at run time t, or nothing where the stream has no sample for it.
  virtual std::optional<VesselSample> At(double t_run_s) const = 0;
  // Why At(t_run_s) gave nothing, for the error message.
  virtual std::string Gap(double t_run_s) const = 0;
};

// vessel_motion: the vessel model (5)-(6) with its Section IV disturbances, or a stream.
class VesselMotionRole final : public Role {
 public:
  // stream, where given, must outlive the role; the model is then not run.
  explicit VesselMotionRole(const Scenario& s, const VesselStream* stream = nullptr);
  void Reset() override;
  // Step k: t_k-1 -> t_k, then the vessel at step k.
  bool Step(std::int64_t k, const StepSamples& in, StepSamples& out) override;
  // A stream's gap at step k.
  std::string NoOutput(std::int64_t k) const override;
  // The vessel at step k, or nothing where a stream has no sample for it.
  std::optional<VesselSample> Output(std::int64_t k) const;
  // t_k -> t_k+1 (the model's RK4 sub-steps; nothing for a stream).
  void Advance(std::int64_t k);
  bool replaying() const { return stream_ != nullptr; }
  // A vessel has no inputs: its state is the step it is at (the stream's position, the
  // model's step); Restore runs the steps up to it again.
  void Save(core::StateWriter& w) const override;
  void Restore(core::StateReader& r, double clock_shift_s) override;

 private:
  // The model's vessel at step k (the plant holding step k's state), as it is.
  VesselSample TrueOutput(std::int64_t k) const;
  // vessel.sensor: truth at step k as the air side receives it, the deck from the sensor's
  // newest sample delivered by then (taken at step m, a multiple of its period, latency
  // steps before), held from history_ (m < k) or truth itself (m == k).
  VesselSample Measured(const VesselSample& truth) const;

  const Scenario& s_;
  const VesselStream* stream_;
  core::VesselPlant plant_;
  std::optional<core::WaveDeck> waves_;  // vessel.waves: the deck's heave and attitude
  bool sensor_ = false;
  std::int64_t sensor_period_ = 1, sensor_latency_ = 0;  // in control steps
  double heave_noise_rms_m_ = 0.0;
  std::vector<VesselSample> history_;  // the true samples of the last steps, by step
  std::int64_t last_k_ = -1;           // the last Step
  mutable VesselSample last_truth_;    // TrueOutput of step last_truth_.k (-1: none yet)
};

// quadrotor_plant: the 6-DOF model (1)-(3) with its disturbances, integrating the command it
// holds (zero-order hold) over each control period.
class QuadrotorPlantRole final : public Role {
 public:
  explicit QuadrotorPlantRole(const Scenario& s);
  void Reset() override;
  // Step k: t_k-1 -> t_k with the command of step k - 1 (where it is finite; else the one held
  // before, as a vehicle keeps what it holds), then the state of step k.
  bool Step(std::int64_t k, const StepSamples& in, StepSamples& out) override;
  QuadrotorSample Output(std::int64_t k) const;
  // t_k -> t_k+1 with input held; command_k names it (QuadrotorSample.command_k of step k+1),
  // autopilot_hold says the input is the vehicle's own hold (AutopilotHold).
  void Advance(std::int64_t k, const core::QuadrotorInput& input, std::int64_t command_k,
               bool autopilot_hold = false);
  // What the plant holds before any command: hover thrust at the initial attitude.
  core::QuadrotorInput HoverInput() const;
  // quadrotor.gear: the deck the gear meets from now on, extrapolated from this vessel sample
  // (VesselState as received: its truth is taken). Before the first, the gear meets nothing.
  // Realtime: as_of_s is the plant's own step time at which the sample arrived (the vessel
  // numbers its steps, and so its times, from its own start), from which it is extrapolated.
  void SeeDeck(const VesselSample& v, std::optional<double> as_of_s = std::nullopt);
  bool on_deck() const { return on_deck_; }
  const std::optional<TouchdownSample>& touchdown() const { return touchdown_; }
  // The stand-in autopilot's hold, its own failsafe when commands stop: thrust that holds
  // hold_altitude_m (the altitude where the hold engaged), corrected for tilt, and torques
  // that level the attitude and stop the yaw rate.
  core::QuadrotorInput AutopilotHold(double hold_altitude_m) const;
  double altitude_m() const { return plant_.state().p_E_m[2]; }
  // The state is finite (the plant never integrates on from a non-finite state).
  bool finite() const;

  // Realtime: the vehicle's own failsafe. Take() each new command as it arrives (received_s
  // on the caller's clock); AdvanceWatched(k, now_s) then integrates t_k -> t_k+1 with the
  // newest command while it is fresh, and with AutopilotHold at the altitude where the hold
  // engaged once it is older than failsafe.plant_command_timeout_s at now_s, or before the
  // first command (hover at the initial altitude). Commands that come back end the hold at
  // once. What changed is returned, for the log.
  struct Watch {
    enum class Change { kNone, kEngaged, kReleased };
    Change change = Change::kNone;
    bool hold = false;
    double command_age_s = 0.0;  // of the newest command at now_s
  };
  void Take(std::int64_t command_k, const core::QuadrotorInput& input, double received_s);
  Watch AdvanceWatched(std::int64_t k, double now_s);
  std::int64_t held_command() const { return held_k_; }
  std::int64_t hold_engagements() const { return hold_engagements_; }
  std::int64_t hold_steps() const { return hold_steps_; }

 private:
  const Scenario& s_;
  core::QuadrotorPlant plant_;
  std::int64_t command_k_ = kNoCommand;
  bool autopilot_hold_ = false;
  // The command watch (realtime).
  core::QuadrotorInput held_;
  std::int64_t held_k_ = kNoCommand;
  double held_at_s_ = 0.0;
  bool holding_ = false;
  double hold_altitude_m_ = 0.0;
  std::int64_t hold_engagements_ = 0, hold_steps_ = 0;
  // quadrotor.gear: the contact, the deck it meets, and the touchdown once it happened (the
  // motors are cut from then on).
  std::optional<core::GearContact> gear_;
  std::optional<core::DeckTrack> deck_;
  bool on_deck_ = false;
  std::optional<TouchdownSample> touchdown_;
  TouchdownSample TouchdownAt(std::int64_t k, double t_s, const core::QuadrotorState& x) const;
};

// disturbance_observer: the observer (13) of the lumped disturbance D, off the critical path:
// once step k and its command are known it gives the estimate of step k and the part of the
// estimate of step k + 1 that they determine (EstimateSample.next), which the controller
// completes with e2 of step k + 1 (docs/modelling.md M12).
class ObserverRole final : public Role {
 public:
  explicit ObserverRole(const Scenario& s);
  // The next Step starts afresh (z(0) = -L e2(0), D_hat(0) = 0).
  void Reset() override {
    started_ = false;
    last_U0_ = core::Vec4::Zero();
    last_k_ = -1;
  }
  // Step k: the estimate from the states of step k, integrated over a control period with U0
  // of the command of step k - 1 (the newest finite one; zero before any), and the prediction
  // of step k + 1 under the command of step k (the newest finite one).
  bool Step(std::int64_t k, const StepSamples& in, StepSamples& out) override;
  // The estimate at step k from the relative state of step k. The first step after Reset
  // starts the observer there; every later one integrates (13) over dt_s with U0_prev, the
  // unsaturated command held over that interval. next is then predicted over a control period
  // under U0_next, the command of step k (named next_command_k).
  EstimateSample Step(std::int64_t k, const core::RelativeState& rel, const core::Vec4& U0_prev,
                      double dt_s, const core::Vec4& U0_next, std::int64_t next_command_k);
  // The same from the two vehicles' samples: the relative model (7)-(9) first.
  EstimateSample Step(const QuadrotorSample& q, const core::VesselKinematics& v,
                      const core::Vec4& U0_prev, double dt_s, const core::Vec4& U0_next,
                      std::int64_t next_command_k);
  // The input of (13) a command gives: its U0, or with controller.anti_windup its U as applied.
  core::Vec4 InputOf(const core::ControlOutput& c) const { return s_.anti_windup ? c.U : c.U0; }
  // The unsaturated command the observer assumes was held over the step that led to q: the
  // command q names (held, where that sample is at hand; else the newest there is); hover
  // where q was reached under the vehicle's own hold (the command is not what was applied)
  // or before any command.
  core::Vec4 AssumedU0(const QuadrotorSample& q, const core::Vec4* held_U0,
                       const core::Vec4* newest_U0) const;
  // Realtime, on each command as it arrives (it names the state q it answers): the estimate
  // of q over the steps since the previous state stepped, with U0_prev the command the plant
  // held into q (AssumedU0), and the prediction of the next step under the command's U0_next;
  // nothing for a state that repeats or precedes the last one stepped.
  std::optional<EstimateSample> StepRealtime(const QuadrotorSample& q,
                                             const core::VesselKinematics& v,
                                             const core::Vec4& U0_prev, const core::Vec4& U0_next,
                                             std::int64_t next_command_k);
  void Save(core::StateWriter& w) const override;
  void Restore(core::StateReader& r, double clock_shift_s) override;

 private:
  const Scenario& s_;
  core::DisturbanceObserver observer_;
  bool started_ = false;
  std::int64_t last_k_ = -1;  // the last state stepped
  core::Vec4 last_U0_ = core::Vec4::Zero();
};

// landing_controller: the backstepping law (16)-(27) with saturation (10), inside the failsafe
// ladder (sim/failsafe.hpp).
class ControllerRole final : public Role {
 public:
  explicit ControllerRole(const Scenario& s);
  // Step k: the command from the states and the estimate of step k, every input fresh. The
  // transition it caused, if any, is last_transition().
  bool Step(std::int64_t k, const StepSamples& in, StepSamples& out) override;
  const std::optional<ModeTransition>& last_transition() const { return last_transition_; }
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
  // The ladder alone, when there is no state to answer (the plant is silent).
  std::optional<ModeTransition> Watch(double now_s, const FlightModeLadder::Views& views);
  // Realtime: the views of an evaluation as the ladder judges them (FlightModeLadder::Judge
  // with the scenario's last step).
  FlightModeLadder::Views Judge(const FlightModeLadder::Views& raw);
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
  std::vector<std::pair<std::string, double>> Figures() const;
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
  const Scenario& s_;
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

}  // namespace shipland::sim
