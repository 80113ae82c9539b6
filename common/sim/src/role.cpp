#include "shipland/sim/role.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "shipland/core/checks.hpp"
#include "shipland/sim/role_params.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::sim {

core::Vec4 HoverU(const core::QuadrotorParams& q) {
  return core::Vec4(q.gravity_mps2, 0.0, 0.0, 0.0);
}
core::Vec4 HoverU(const Scenario& s) {
  return HoverU(s.quadrotor);
}

double StepTime(const SimulationSettings& s, std::int64_t k) {
  return static_cast<double>(k) * s.control_dt_s;
}
double StepTime(const Scenario& s, std::int64_t k) {
  return StepTime(s.sim, k);
}

double PlantTime(const SimulationSettings& s, std::int64_t k, int j) {
  return static_cast<double>(k * PlantStepsPerControlStep(s) + j) * s.plant_dt_s;
}
double PlantTime(const Scenario& s, std::int64_t k, int j) {
  return PlantTime(s.sim, k, j);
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
