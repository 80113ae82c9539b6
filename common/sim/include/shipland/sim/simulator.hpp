// The single-process reference simulator. Per control step k -> k+1: the vessel and the
// quadrotor advance over the control period with the command of step k held (zero-order
// hold), then the observer updates from the new relative state, then the controller computes
// the command of step k+1. The distributed system runs the same objects in the same order.
#pragma once

#include <cstdint>

#include "shipland/core/controller.hpp"
#include "shipland/core/observer.hpp"
#include "shipland/core/plant.hpp"
#include "shipland/core/relative_model.hpp"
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

// The true lumped disturbance (12) for a command, given both plants at time t.
core::Vec4 TrueLumpedDisturbance(const Scenario& s, const core::QuadrotorPlant& quad,
                                 const core::VesselPlant& vessel, double t_s,
                                 const core::ControlOutput& control, core::Vec4* d_out);

class Simulator {
 public:
  explicit Simulator(const Scenario& scenario);

  // Back to t = 0; record() then holds step 0.
  void Reset();
  // Advances one control step; record() then holds the new step.
  void Advance();
  bool Done() const { return record_.k >= steps_; }

  const StepRecord& record() const { return record_; }
  std::int64_t control_steps() const { return steps_; }
  const Scenario& scenario() const { return scenario_; }

 private:
  void Sense(double t);    // states and relative model at t
  void Command(double t);  // observer estimate in, command out

  Scenario scenario_;
  std::int64_t steps_;
  int substeps_;
  core::QuadrotorPlant quad_;
  core::VesselPlant vessel_;
  core::DisturbanceObserver observer_;
  core::BacksteppingController controller_;
  StepRecord record_;
};

}  // namespace shipland::sim
