// The single-process reference simulator: the four roles of sim/roles.hpp composed as the
// topology (sim/topology.hpp) declares them, each role's step k fed the samples it reads at the
// lag it reads them. Per control step k -> k+1: the vessel and the quadrotor advance over the
// control period with the command of step k held (zero-order hold), then the observer updates
// from the new relative state, then the controller computes the command of step k+1. A
// lockstep process runs the same Role::Step on the samples DDS brought it.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "shipland/core/relative_model.hpp"
#include "shipland/sim/roles.hpp"
#include "shipland/sim/scenario.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::sim {

// Everything known at control step k, after the controller ran.
struct StepRecord {
  std::int64_t k = 0;
  double t_s = 0.0;
  core::QuadrotorState quadrotor;
  core::VesselState vessel;  // as it was (vessel.sensor: not as measured)
  core::VesselKinematics vessel_kinematics;
  core::DeckAttitude deck;             // level for the paper's vessel
  core::DeckSensorError sensor_error;  // what the air side received less the above
  core::RelativeState rel;
  core::Vec4 Dhat = core::Vec4::Zero();  // observer's estimate at t_k
  core::ControlOutput control;           // command computed at t_k, held until t_{k+1}
  core::QuadrotorInput input;            // that command as thrust and torques
  core::Vec4 d = core::Vec4::Zero();     // (8) at t_k with the noise held from t_k
  core::Vec4 D = core::Vec4::Zero();     // (12): U - U0 + d, simulation truth
  LandingPhase phase = LandingPhase::kNone;
  bool on_deck = false;
  DeckForecast forecast;  // landing.window: the command's (CommandSample::forecast)
  // vessel.estimator: the deck the command's law used (CommandSample::deck_estimate).
  std::optional<core::DeckEstimate> deck_estimate;
  core::Vec3 landing_point_E = core::Vec3::Zero();  // LandingPointOf the vessel as it was
  // landing.horizontal: the horizontal disturbance acceleration in E, true and as the loop's
  // observer had it (CommandSample::horizontal_dhat), m/s^2 (docs/modelling.md L6a).
  std::array<double, 2> horizontal_D = {0.0, 0.0};
  std::array<double, 2> horizontal_Dhat = {0.0, 0.0};
};

class Simulator {
 public:
  // stream, where given (a replay scenario's vessel source), drives the vessel role in place
  // of its model, as in vessel_motion; it must outlive the simulator. A step the stream has no
  // sample for throws std::runtime_error with the stream's reason.
  explicit Simulator(const Scenario& scenario, const VesselStream* stream = nullptr);
  // A copy goes on from where the original is, as it would (each role holds its own
  // parameters and state): the same steps, bit for bit.
  Simulator(const Simulator&) = default;
  Simulator& operator=(const Simulator&) = default;

  // Back to t = 0; record() then holds step 0.
  void Reset();
  // Advances one control step; record() then holds the new step.
  void Advance();
  bool Done() const { return record_.k >= steps_; }

  const StepRecord& record() const { return record_; }
  std::int64_t control_steps() const { return steps_; }
  const Scenario& scenario() const { return scenario_; }
  // The controller's mode transitions, time per mode, commands not applied and divergence,
  // as the landing_controller process reports them.
  const ControllerRole::Stats& controller_stats() const { return controller_.stats(); }
  std::vector<std::pair<std::string, double>> controller_figures() const {
    return controller_.Figures();
  }
  const ControllerRole& controller() const { return controller_; }
  // quadrotor.gear: the touchdown, once it happened.
  const std::optional<TouchdownSample>& touchdown() const { return plant_.touchdown(); }

 private:
  // Step k of every role in the diagram's order, then the record: relative model, estimate,
  // command, true D.
  void Close(std::int64_t k);
  enum class Which { kVessel, kPlant, kObserver, kController };
  Role& RoleOf(Which w);
  struct Block {
    Which role;
    // What the role reads in lockstep, as the slot it comes from and whether of this step (lag
    // 0) or the one before (a clock only, the vessel's lead, is not read).
    std::vector<std::pair<StepSlot, bool>> inputs;
  };

  Scenario scenario_;
  std::int64_t steps_;
  VesselMotionRole vessel_;
  QuadrotorPlantRole plant_;
  ObserverRole observer_;
  ControllerRole controller_;
  std::vector<Block> blocks_;
  StepSamples now_, prev_;  // the samples of step k and of step k - 1
  StepRecord record_;
};

}  // namespace shipland::sim
