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

#include "shipland/core/controller.hpp"
#include "shipland/core/observer.hpp"
#include "shipland/core/plant.hpp"
#include "shipland/core/relative_model.hpp"
#include "shipland/sim/failsafe.hpp"
#include "shipland/sim/scenario.hpp"

namespace shipland::sim {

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
  core::VesselDisturbanceTerms truth;  // simulation truth: the terms behind the motion
};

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
};

// What the observer role gives for step k (the DisturbanceEstimate sample).
struct EstimateSample {
  std::int64_t k = 0;
  double t_s = 0.0;
  core::Vec4 Dhat = core::Vec4::Zero();
  core::Vec4 z = core::Vec4::Zero();
};

// What the controller role gives for step k (the ControlCommand and LandingStatus samples).
struct CommandSample {
  std::int64_t k = 0;
  double t_s = 0.0;
  core::ControlOutput control;  // computed at t_k, held until t_k+1
  core::QuadrotorInput input;   // the same command as thrust and torques (docs/modelling.md M5)
  core::Vec4 e1 = core::Vec4::Zero();
  core::Vec4 e2 = core::Vec4::Zero();
  bool within_touchdown_band = false;       // |z_e| < kTouchdownBand_m
  FlightMode mode = FlightMode::kTracking;  // the failsafe ladder's (sim/failsafe.hpp)
  std::string outside_envelope;             // where rel left failsafe.relative, or empty
};
inline constexpr double kTouchdownBand_m = 0.05;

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
class VesselMotionRole {
 public:
  // stream, where given, must outlive the role; the model is then not run.
  explicit VesselMotionRole(const Scenario& s, const VesselStream* stream = nullptr);
  void Reset();
  // The vessel at step k, or nothing where a stream has no sample for it.
  std::optional<VesselSample> Output(std::int64_t k) const;
  // t_k -> t_k+1 (the model's RK4 sub-steps; nothing for a stream).
  void Advance(std::int64_t k);
  bool replaying() const { return stream_ != nullptr; }

 private:
  const Scenario& s_;
  const VesselStream* stream_;
  core::VesselPlant plant_;
};

// quadrotor_plant: the 6-DOF model (1)-(3) with its disturbances, integrating the command it
// holds (zero-order hold) over each control period.
class QuadrotorPlantRole {
 public:
  explicit QuadrotorPlantRole(const Scenario& s);
  void Reset();
  QuadrotorSample Output(std::int64_t k) const;
  // t_k -> t_k+1 with input held; command_k names it (QuadrotorSample.command_k of step k+1),
  // autopilot_hold says the input is the vehicle's own hold (AutopilotHold).
  void Advance(std::int64_t k, const core::QuadrotorInput& input, std::int64_t command_k,
               bool autopilot_hold = false);
  // What the plant holds before any command: hover thrust at the initial attitude.
  core::QuadrotorInput HoverInput() const;
  // The stand-in autopilot's hold, its own failsafe when commands stop: thrust that holds
  // hold_altitude_m (the altitude where the hold engaged), corrected for tilt, and torques
  // that level the attitude and stop the yaw rate.
  core::QuadrotorInput AutopilotHold(double hold_altitude_m) const;
  double altitude_m() const { return plant_.state().p_E_m[2]; }
  // The state is finite (the plant never integrates on from a non-finite state).
  bool finite() const;
  const core::QuadrotorPlant& plant() const { return plant_; }

 private:
  const Scenario& s_;
  core::QuadrotorPlant plant_;
  std::int64_t command_k_ = kNoCommand;
  bool autopilot_hold_ = false;
};

// disturbance_observer: the observer (13) of the lumped disturbance D.
class ObserverRole {
 public:
  explicit ObserverRole(const Scenario& s);
  // The next Step starts afresh (z(0) = -L e2(0), D_hat(0) = 0).
  void Reset() { started_ = false; }
  // The estimate at step k from the relative state of step k. The first step after Reset
  // starts the observer there; every later one integrates (13) over dt_s with U0_prev, the
  // unsaturated command held over that interval.
  EstimateSample Step(std::int64_t k, const core::RelativeState& rel, const core::Vec4& U0_prev,
                      double dt_s);
  // The same from the two vehicles' samples: the relative model (7)-(9) first.
  EstimateSample Step(const QuadrotorSample& q, const core::VesselKinematics& v,
                      const core::Vec4& U0_prev, double dt_s);

 private:
  const Scenario& s_;
  core::DisturbanceObserver observer_;
  bool started_ = false;
};

// landing_controller: the backstepping law (16)-(27) with saturation (10), inside the failsafe
// ladder (sim/failsafe.hpp).
class ControllerRole {
 public:
  explicit ControllerRole(const Scenario& s);

  // What one step sees: the state to answer, the newest valid vessel state and estimate, and
  // how fresh each input is at now_s (on the clock the views were measured on).
  struct Inputs {
    double now_s = 0.0;
    FlightModeLadder::Views views;
    const QuadrotorSample* q = nullptr;              // required
    const core::VesselKinematics* vessel = nullptr;  // the newest valid; required
    bool vessel_new = false;                         // a sample not seen by an earlier step
    const core::Vec4* Dhat = nullptr;                // the newest valid estimate, or none
  };
  // One step of the controller with its failsafes: the ladder is updated from the views, the
  // law runs in its mode (StepInMode; in NO_ESTIMATE and worse with the last good D_hat
  // decayed), and a relative state outside failsafe.relative latches ABORT. With every input
  // fresh it is Step(*q, *vessel, *Dhat) exactly. The transition, if any, is in *transition.
  CommandSample Step(const Inputs& in, std::optional<ModeTransition>* transition);
  FlightMode mode() const { return ladder_.mode(); }
  // The ladder alone, when there is no state to answer (the plant is silent).
  std::optional<ModeTransition> Watch(double now_s, const FlightModeLadder::Views& views);
  // The ladder back at TRACKING, nothing known of the deck.
  void Reset();
  // Fresh views of step k's inputs, for a composition where nothing is ever stale (the
  // simulator, lockstep).
  static FlightModeLadder::Views FreshViews(std::int64_t k);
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

 private:
  const Scenario& s_;
  core::BacksteppingController controller_;
  core::BacksteppingController hold_controller_;
  FlightModeLadder ladder_;
  DeckBound deck_;
  core::Vec4 last_good_Dhat_ = core::Vec4::Zero();
  double degraded_since_s_ = 0.0;
  // HOLD_CLEAR and ABORT never descend: the altitude (absolute) at which the hold began.
  double hold_floor_m_ = 0.0;
};

// The true lumped disturbance (12) of a command, from the two vehicles' truth at t_k, which
// only a simulator knows; *d_out, where given, receives d of (8).
core::Vec4 TrueLumpedDisturbance(const Scenario& s, const core::Vec3& eta1_rad,
                                 const core::QuadrotorDisturbanceTerms& quad_truth,
                                 const core::VesselDisturbanceTerms& vessel_truth,
                                 const core::ControlOutput& control, core::Vec4* d_out);

}  // namespace shipland::sim
