// What every role of the landing system shares: the samples a role gives for step k, the
// samples of one step by topic, the step times, and the entry point every role has (Role). The
// four roles are sim/vessel_role.hpp, plant_role.hpp, observer_role.hpp and controller_role.hpp
// (sim/roles.hpp has them all). `shipland sim` composes them in one process (sim/simulator.hpp);
// each component process binds the same role to DDS readers and writers (components/). Which
// role reads and writes which topic is declared once, in sim/topology.hpp.
//
// A role's constructor throws core::ParameterError for parameters it cannot run with, naming
// the parameter, the value and what is allowed. A role owns its state and parameters, takes the
// inputs of step k as core types and returns its outputs of step k. It reads no clock and knows no
// middleware: time comes in as the step number, from which every role derives the same simulated
// times (StepTime, PlantTime).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "shipland/core/controller.hpp"
#include "shipland/core/observer.hpp"
#include "shipland/core/plant.hpp"
#include "shipland/core/relative_model.hpp"
#include "shipland/core/state_io.hpp"
#include "shipland/sim/failsafe.hpp"
#include "shipland/sim/landing.hpp"
#include "shipland/sim/live.hpp"
#include "shipland/sim/role_params.hpp"
#include "shipland/sim/scenario.hpp"

namespace shipland::sim {

// s, once its step settings (from which every role derives its times) are checked; throws
// core::ParameterError (the core checks its own parameters).
const Scenario& Checked(const Scenario& s);

// Hover: U = [g, 0, 0, 0], what the plant holds before any command (realtime start).
core::Vec4 HoverU(const core::QuadrotorParams& q);
core::Vec4 HoverU(const Scenario& s);

// Simulated time of control step k, and of plant sub-step j of control step k.
double StepTime(const SimulationSettings& s, std::int64_t k);
double StepTime(const Scenario& s, std::int64_t k);
double PlantTime(const SimulationSettings& s, std::int64_t k, int j);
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
// What a sample's deck sensor got wrong: its seven deck quantities less the truth's.
core::DeckSensorError DeckErrorOf(const VesselSample& measured, const VesselSample& truth);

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
  // vessel.estimator: the deck the law used, as the estimator gave it at t_s.
  std::optional<core::DeckEstimate> deck_estimate;
  // landing.horizontal: the observed horizontal disturbance acceleration in E, m/s^2 (L6a).
  std::array<double, 2> horizontal_dhat = {0.0, 0.0};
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
  // The LandingStatus of command is published with it (timing.status_rate_hz, the
  // controller's StatusDue); a command that is not finite is never published.
  bool status_due = true;
};
// The slot of a per-step topic in StepSamples (kNone for a topic without one), and the copy of
// that slot's sample from `from` to `to` (false for kNone): found once, copied every step.
enum class StepSlot { kVessel, kQuadrotor, kEstimate, kCommand, kNone };
StepSlot SlotOf(const char* topic);
bool CopySlot(StepSlot slot, const StepSamples& from, StepSamples& to);

// The entry points every role has. Step k of a composition where nothing is ever stale (the
// simulator; a lockstep run): `shipland sim` composes the roles from the topology with it
// (Simulator), and each lockstep process runs its role's Step on the samples it received, so
// the two are one computation. StepLive, one realtime step on what has come (sim/live.hpp):
// each process runs it in realtime, paced by its clock (a paced role) or on its trigger.
class Role {
 public:
  virtual ~Role() = default;
  virtual void Reset() = 0;
  // Step k from in, which holds each input the topology declares for the role, at step
  // k - lag (the command of step k - 1; none at step 0); writes the role's outputs of step k
  // into out. False where it has none (a replayed stream without a sample for step k).
  virtual bool Step(std::int64_t k, const StepSamples& in, StepSamples& out) = 0;
  // Realtime: one step on in (its inputs picked as the topology declares), its outputs handed
  // to out as they are made. False where the role cannot go on (NoOutput(in.k) says why).
  virtual bool StepLive(const LiveSamples& in, LiveOut& out) = 0;
  // What the last Step or StepLive has to tell (a mode transition, a touchdown, the vehicle's
  // own hold): called after each, in both modes.
  virtual void Report(RoleReport& report) { (void)report; }
  // The role's figures of the run so far (name with unit, value), for its ComponentStatus at
  // the start and the end of a run.
  virtual std::vector<std::pair<std::string, double>> Figures() const { return {}; }
  // Why the role cannot step on after its last step (a plant whose state is not finite), or
  // empty; checked after each step, before its outputs are published in lockstep.
  virtual std::string Fault() const { return {}; }
  // Why a run that went to its end failed (the loop diverged), or empty.
  virtual std::string Failure() const { return {}; }
  // Realtime, a role that answers states (RoleSpec::answers): how long the last state waits
  // for the sample that answers it before the run is done without it.
  virtual double EndWaitS() const;
  // Realtime, a paced role: whether it keeps the control period (a stream replayed unpaced
  // does not).
  virtual bool Paced() const { return true; }
  // What the role's first log line says of it beyond the steps (", vessel from the model").
  virtual std::string Describe() const { return {}; }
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
  // Realtime: whether the stream is played at the control period (false: as fast as it goes).
  virtual bool paced() const { return true; }
  // Where it comes from, for the log ("a recorded stream", "a live ROS 2 topic").
  virtual std::string Describe() const { return "a recorded stream"; }
};

}  // namespace shipland::sim
