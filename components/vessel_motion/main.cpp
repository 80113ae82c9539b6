// vessel_motion (ship side): the vessel model (5)-(6) with its Section IV disturbances,
// publishing VesselState and, as simulation truth, the disturbance terms it applied.
#include <spdlog/spdlog.h>

#include "shipland/components/component.hpp"
#include "shipland/components/loop.hpp"
#include "shipland/core/plant.hpp"
#include "shipland/dds/conversions.hpp"

namespace core = shipland::core;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;
namespace components = shipland::components;
namespace topics = shipland::dds::topics;

namespace {

int Run(components::Component& c) {
  const sim::Scenario& s = c.scenario();
  auto& state_out = c.Output<msg::VesselStatePubSubType>(topics::kVesselState, 2);
  auto& truth_out = c.Output<msg::VesselTruthPubSubType>(topics::kVesselTruth, 0);
  auto* command =
      c.lockstep() ? &c.Input<msg::ControlCommandPubSubType>(topics::kControlCommand) : nullptr;
  if (!c.Start()) return 1;

  core::VesselPlant vessel(s.vessel, s.vessel_disturbance);
  vessel.Reset(s.vessel_initial);
  const std::int64_t steps = s.ControlSteps();
  const int sub = s.PlantStepsPerControlStep();
  const double dt_plant = s.sim.plant_dt_s, dt_control = s.sim.control_dt_s;

  auto publish = [&](std::int64_t k) {
    const double t = static_cast<double>(k) * dt_control;
    msg::VesselState m = sdds::ToMsg(vessel.state(), vessel.Kinematics());
    sdds::StampNow(m.stamp(), static_cast<std::uint64_t>(k), t);
    state_out.Publish(m);
    msg::VesselTruth truth = sdds::ToMsg(vessel.DisturbanceAt(t));
    truth.stamp(m.stamp());
    truth_out.Publish(truth);
  };
  auto advance = [&](std::int64_t k) {
    for (int j = 0; j < sub; ++j) {
      vessel.Step(static_cast<double>(k * sub + j) * dt_plant, dt_plant);
    }
  };

  spdlog::info("{} mode, {} steps of {} s", c.mode(), steps, dt_control);
  if (c.lockstep()) {
    publish(0);
    for (std::int64_t k = 0; k < steps; ++k) {
      // Step k -> k+1 only once the command of step k exists (lockstep).
      if (!c.WaitUntil([&] { return components::LatestSeq(*command) >= k; },
                       "ControlCommand " + std::to_string(k))) {
        return 1;
      }
      advance(k);
      publish(k + 1);
    }
  } else {
    components::Pacer pacer(dt_control);
    for (std::int64_t k = 0; k <= steps && !components::Component::StopRequested(); ++k) {
      pacer.Wait();
      publish(k);
      if (k < steps) advance(k);
    }
  }
  c.Finish();
  spdlog::info("done at t = {} s", static_cast<double>(steps) * dt_control);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return components::RunComponent(
      argc, argv, "vessel_motion",
      "Ship side: the vessel's 4-DOF motion (5)-(6), published as VesselState over DDS", Run);
}
