// The single-process reference simulator: the four roles of sim/roles.hpp bound to each other
// directly. Per control step k -> k+1: the vessel and the quadrotor advance over the control
// period with the command of step k held (zero-order hold), then the observer updates from the
// new relative state, then the controller computes the command of step k+1. The component
// processes bind the same roles to DDS, in the order sim/topology.hpp declares.
#pragma once

#include <cstdint>

#include "shipland/core/relative_model.hpp"
#include "shipland/sim/roles.hpp"
#include "shipland/sim/scenario.hpp"

namespace shipland::sim {

// Everything known at control step k, after the controller ran.
struct StepRecord {
  std::int64_t k = 0;
  double t_s = 0.0;
  core::QuadrotorState quadrotor;
  core::VesselState vessel;
  core::VesselKinematics vessel_kinematics;
  core::RelativeState rel;
  core::Vec4 Dhat = core::Vec4::Zero();  // observer's estimate at t_k
  core::ControlOutput control;           // command computed at t_k, held until t_{k+1}
  core::QuadrotorInput input;            // that command as thrust and torques
  core::Vec4 d = core::Vec4::Zero();     // (8) at t_k with the noise held from t_k
  core::Vec4 D = core::Vec4::Zero();     // (12): U - U0 + d, simulation truth
};

class Simulator {
 public:
  explicit Simulator(const Scenario& scenario);
  Simulator(const Simulator&) = delete;  // the roles refer to scenario_
  Simulator& operator=(const Simulator&) = delete;

  // Back to t = 0; record() then holds step 0.
  void Reset();
  // Advances one control step; record() then holds the new step.
  void Advance();
  bool Done() const { return record_.k >= steps_; }

  const StepRecord& record() const { return record_; }
  std::int64_t control_steps() const { return steps_; }
  const Scenario& scenario() const { return scenario_; }

 private:
  // Step k from the plants' outputs: relative model, estimate, command, true D.
  void Close(std::int64_t k, const core::Vec4& U0_prev);

  Scenario scenario_;
  std::int64_t steps_;
  VesselMotionRole vessel_;
  QuadrotorPlantRole plant_;
  ObserverRole observer_;
  ControllerRole controller_;
  StepRecord record_;
};

}  // namespace shipland::sim
