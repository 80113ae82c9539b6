#include "shipland/sim/role.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "shipland/core/checks.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::sim {

const Scenario& Checked(const Scenario& s) {
  core::RequirePositive("sim.horizon_s", s.sim.horizon_s);
  core::RequirePositive("sim.plant_dt_s", s.sim.plant_dt_s);
  core::RequirePositive("sim.control_dt_s", s.sim.control_dt_s);
  core::RequirePositive("sim.noise_dt_s", s.sim.noise_dt_s);
  if (s.PlantStepsPerControlStep() < 1 || s.PlantStepsPerNoiseDraw() < 1 || s.ControlSteps() < 1) {
    throw core::ParameterError(
        "sim: control_dt_s and noise_dt_s must be whole multiples of plant_dt_s, and horizon_s "
        "at least one control step");
  }
  return s;
}

core::Vec4 HoverU(const Scenario& s) {
  return core::Vec4(s.quadrotor.gravity_mps2, 0.0, 0.0, 0.0);
}

double StepTime(const Scenario& s, std::int64_t k) {
  return static_cast<double>(k) * s.sim.control_dt_s;
}

double PlantTime(const Scenario& s, std::int64_t k, int j) {
  return static_cast<double>(k * s.PlantStepsPerControlStep() + j) * s.sim.plant_dt_s;
}

StepSlot SlotOf(const char* topic) {
  namespace t = topology;
  const auto is = [topic](const char* name) { return std::strcmp(topic, name) == 0; };
  if (is(t::kVesselState) || is(t::kVesselTruth)) return StepSlot::kVessel;
  if (is(t::kQuadrotorState) || is(t::kQuadrotorTruth)) return StepSlot::kQuadrotor;
  if (is(t::kDisturbanceEstimate)) return StepSlot::kEstimate;
  if (is(t::kControlCommand) || is(t::kLandingStatus)) return StepSlot::kCommand;
  return StepSlot::kNone;
}

bool CopySlot(StepSlot slot, const StepSamples& from, StepSamples& to) {
  switch (slot) {
    case StepSlot::kVessel:
      to.vessel = from.vessel;
      return true;
    case StepSlot::kQuadrotor:
      to.quadrotor = from.quadrotor;
      return true;
    case StepSlot::kEstimate:
      to.estimate = from.estimate;
      return true;
    case StepSlot::kCommand:
      to.command = from.command;
      return true;
    case StepSlot::kNone:
      break;
  }
  return false;
}

}  // namespace shipland::sim

namespace shipland::sim {

double Role::EndWaitS() const {
  return std::numeric_limits<double>::infinity();
}

}  // namespace shipland::sim
