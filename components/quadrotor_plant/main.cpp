// quadrotor_plant (air side, stands in for the vehicle): the 6-DOF model (1)-(3) with its
// Section IV disturbances, driven by ControlCommand's thrust and torques held over each step.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <vector>

#include "shipland/components/component.hpp"
#include "shipland/components/loop.hpp"
#include "shipland/core/plant.hpp"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/conversions.hpp"

namespace core = shipland::core;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;
namespace components = shipland::components;
namespace topics = shipland::dds::topics;

namespace {

// QuadrotorState.command_seq while no command has been held yet (realtime start: hover).
constexpr std::uint64_t kNoCommand = ~std::uint64_t{0};

// Latency from a QuadrotorState's publish to this process receiving the command computed from
// it, both on this host's steady clock.
void ReportLatency(std::vector<std::int64_t>& ns) {
  if (ns.empty()) return;
  std::sort(ns.begin(), ns.end());
  auto at = [&](double q) { return ns[static_cast<std::size_t>(q * (ns.size() - 1))] / 1e3; };
  spdlog::info(
      "state->command latency over {} commands: p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us",
      ns.size(), at(0.5), at(0.99), ns.back() / 1e3);
}

int Run(components::Component& c) {
  const sim::Scenario& s = c.scenario();
  auto& state_out = c.Output<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState, 2);
  auto& truth_out = c.Output<msg::QuadrotorTruthPubSubType>(topics::kQuadrotorTruth, 0);
  auto& command = c.Input<msg::ControlCommandPubSubType>(topics::kControlCommand);
  if (!c.Start()) return 1;

  core::QuadrotorPlant quad(s.quadrotor, s.quadrotor_disturbance, s.PlantStepsPerNoiseDraw(),
                            s.sim.seed);
  quad.Reset(s.quadrotor_initial);
  const std::int64_t steps = s.ControlSteps();
  const int sub = s.PlantStepsPerControlStep();
  const double dt_plant = s.sim.plant_dt_s, dt_control = s.sim.control_dt_s;
  std::vector<std::int64_t> latency_ns;
  latency_ns.reserve(static_cast<std::size_t>(steps) + 1);

  std::uint64_t held_seq = 0;
  auto publish = [&](std::int64_t k) {
    const double t = static_cast<double>(k) * dt_control;
    msg::QuadrotorState m = sdds::ToMsg(quad.state());
    m.command_seq(held_seq);
    sdds::StampNow(m.stamp(), static_cast<std::uint64_t>(k), t);
    state_out.Publish(m);
    msg::QuadrotorTruth truth = sdds::ToMsg(quad.DisturbanceAt(t));
    truth.stamp(m.stamp());
    truth_out.Publish(truth);
  };
  auto advance = [&](std::int64_t k, const core::QuadrotorInput& in) {
    for (int j = 0; j < sub; ++j) {
      quad.Step(static_cast<double>(k * sub + j) * dt_plant, dt_plant, in);
    }
  };
  auto note_latency = [&](const sdds::Received<msg::ControlCommand>& r) {
    command.MarkUsed(r);
    latency_ns.push_back(r.receive_steady_ns - r.sample.state_publish_steady_ns());
  };

  spdlog::info("{} mode, {} steps of {} s (plant step {} s, seed {})", c.mode(), steps, dt_control,
               dt_plant, s.sim.seed);
  if (c.lockstep()) {
    publish(0);
    for (std::int64_t k = 0; k < steps; ++k) {
      if (!c.WaitUntil([&] { return components::LatestSeq(command) >= k; },
                       "ControlCommand " + std::to_string(k))) {
        return 1;
      }
      const auto cmd = command.mailbox().Latest();
      if (static_cast<std::int64_t>(cmd->sample.stamp().seq()) != k) {
        spdlog::error("lockstep broken: expected ControlCommand {}, got {}", k,
                      cmd->sample.stamp().seq());
        return 1;
      }
      note_latency(*cmd);
      held_seq = static_cast<std::uint64_t>(k);
      advance(k, sdds::QuadrotorInputFromMsg(cmd->sample));
      publish(k + 1);
    }
  } else {
    // Until the first command arrives, hold hover thrust at the initial attitude.
    core::QuadrotorInput held =
        core::ThrustTorqueFromInput(s.quadrotor, s.quadrotor_initial.eta_rad,
                                    core::Vec4(s.quadrotor.gravity_mps2, 0.0, 0.0, 0.0));
    std::int64_t last_cmd = -1;
    components::Pacer pacer(dt_control);
    held_seq = kNoCommand;  // hover, until the first command arrives
    for (std::int64_t k = 0; k <= steps && !components::Component::StopRequested(); ++k) {
      pacer.Wait();
      // State k carries the seq of the command held over the step that led to it; then the
      // newest command is taken up for the next step.
      publish(k);
      const auto cmd = command.mailbox().Latest();
      if (cmd && static_cast<std::int64_t>(cmd->sample.stamp().seq()) != last_cmd) {
        last_cmd = static_cast<std::int64_t>(cmd->sample.stamp().seq());
        held = sdds::QuadrotorInputFromMsg(cmd->sample);
        held_seq = cmd->sample.stamp().seq();
        note_latency(*cmd);
      }
      if (k < steps) advance(k, held);
    }
  }
  c.Finish();
  ReportLatency(latency_ns);
  spdlog::info("done at t = {} s", static_cast<double>(steps) * dt_control);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return components::RunComponent(
      argc, argv, "quadrotor_plant",
      "Air side: the quadrotor's 6-DOF dynamics (1)-(3), driven by ControlCommand over DDS", Run);
}
