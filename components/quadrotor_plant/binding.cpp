// quadrotor_plant (air side, stands in for the vehicle): the plant role bound to DDS. It
// publishes QuadrotorState and QuadrotorTruth for every step and integrates the ControlCommand
// it holds over each control period.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <vector>

#include "shipland/components/bindings.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/sim/roles.hpp"

namespace components = shipland::components;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;
namespace topics = shipland::dds::topics;

namespace {

// Latency from a QuadrotorState's publish to this process receiving the command computed from
// it, both on this host's steady clock: figures of the final ComponentStatus (`shipland bench`
// reads them from the recording), and a log line for people.
void ReportLatency(components::Component& c, std::vector<std::int64_t>& ns) {
  if (ns.empty()) return;
  std::sort(ns.begin(), ns.end());
  auto at = [&](double q) { return ns[static_cast<std::size_t>(q * (ns.size() - 1))] / 1e3; };
  c.SetFigure("state_to_command_commands", static_cast<double>(ns.size()));
  c.SetFigure("state_to_command_p50_us", at(0.5));
  c.SetFigure("state_to_command_p99_us", at(0.99));
  c.SetFigure("state_to_command_max_us", ns.back() / 1e3);
  spdlog::info(
      "state->command latency over {} commands: p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us",
      ns.size(), at(0.5), at(0.99), ns.back() / 1e3);
}

}  // namespace

namespace shipland::components {

int BindQuadrotorPlant(components::Component& c) {
  sim::QuadrotorPlantRole plant(c.scenario());
  auto& state_out = c.Out<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState);
  auto& truth_out = c.Out<msg::QuadrotorTruthPubSubType>(topics::kQuadrotorTruth);
  auto& command = c.In<msg::ControlCommandPubSubType>(topics::kControlCommand);
  if (!c.Start()) return 1;

  std::int64_t hold_engagements = 0, hold_steps = 0;
  std::vector<std::int64_t> latency_ns;
  latency_ns.reserve(static_cast<std::size_t>(c.steps()) + 1);
  auto publish = [&](std::int64_t k) {
    const sim::QuadrotorSample q = plant.Output(k);
    msg::QuadrotorState m = sdds::StateMsgOf(q);
    state_out.Publish(m);
    msg::QuadrotorTruth truth = sdds::TruthMsgOf(q);
    truth.stamp(m.stamp());
    truth_out.Publish(truth);
  };
  auto take = [&](const sdds::Received<msg::ControlCommand>& r) {
    command.MarkUsed(r);
    latency_ns.push_back(r.receive_steady_ns - r.sample.state_publish_steady_ns());
    return sdds::QuadrotorInputFromMsg(r.sample);
  };

  spdlog::info("{} mode, {} steps of {} s (plant step {} s, seed {})", c.mode(), c.steps(),
               c.scenario().sim.control_dt_s, c.scenario().sim.plant_dt_s, c.scenario().sim.seed);
  bool ok = false;
  if (c.lockstep()) {
    // State n from the command of step n - 1.
    ok = c.RunLockstep([&](std::int64_t n) {
      if (n > 0) {
        const auto cmd = command.Latest();
        if (static_cast<std::int64_t>(cmd->sample.stamp().seq()) != n - 1) {
          spdlog::error("lockstep broken: expected ControlCommand {}, got {}", n - 1,
                        cmd->sample.stamp().seq());
          return false;
        }
        plant.Advance(n - 1, take(*cmd), n - 1);
        if (!plant.finite()) {
          spdlog::error("the plant's state is not finite after step {}: stopping", n - 1);
          return false;
        }
      }
      publish(n);
      return true;
    });
  } else {
    // State n, then the newest valid command is taken up for the step n -> n+1. Without a
    // fresh one for failsafe.plant_command_timeout_s (or before the first), the stand-in
    // autopilot holds (AutopilotHold) until commands return. After a stall the steps that are
    // past are integrated with what the plant holds, not published in a burst.
    const double timeout_s = c.scenario().failsafe.plant_command_timeout_s;
    shipland::core::QuadrotorInput held = plant.HoverInput();
    std::int64_t held_k = sim::kNoCommand;
    std::int64_t held_at_ns = 0;
    bool holding = false;
    double hold_altitude_m = plant.altitude_m();
    auto advance = [&](std::int64_t n) {
      const auto cmd = command.Latest();
      if (cmd && static_cast<std::int64_t>(cmd->sample.stamp().seq()) != held_k) {
        held_k = static_cast<std::int64_t>(cmd->sample.stamp().seq());
        held = take(*cmd);
        held_at_ns = cmd->receive_steady_ns;
      }
      const bool hold = held_k == sim::kNoCommand ||
                        static_cast<double>(sdds::SteadyNowNs() - held_at_ns) * 1e-9 > timeout_s;
      if (hold != holding && held_k != sim::kNoCommand) {
        if (hold) {
          ++hold_engagements;
          spdlog::warn(
              "no fresh command for {:.3f} s (failsafe.plant_command_timeout_s) at step "
              "{}: the autopilot holds",
              static_cast<double>(sdds::SteadyNowNs() - held_at_ns) * 1e-9, n);
        } else {
          spdlog::info("commands are back at step {}: following ControlCommand {}", n, held_k);
        }
      }
      if (hold && !holding) hold_altitude_m = plant.altitude_m();
      holding = hold;
      if (hold) ++hold_steps;
      plant.Advance(n, hold ? plant.AutopilotHold(hold_altitude_m) : held, held_k, hold);
      if (!plant.finite()) {
        spdlog::error("the plant's state is not finite after step {} (t = {} s): stopping", n,
                      sim::StepTime(c.scenario(), n + 1));
        return false;
      }
      return true;
    };
    ok = c.RunPaced(
        [&](std::int64_t n) {
          publish(n);
          return n < c.steps() ? advance(n) : true;
        },
        true, advance);
    c.SetFigure("autopilot_hold_engagements", static_cast<double>(hold_engagements));
    c.SetFigure("autopilot_hold_steps", static_cast<double>(hold_steps));
    c.SetFigure("stalls", static_cast<double>(c.stalls()));
    c.SetFigure("stalled_steps", static_cast<double>(c.stalled_steps()));
  }
  if (!ok) return 1;
  ReportLatency(c, latency_ns);
  c.Finish();
  spdlog::info("{}", c.EndText());
  return 0;
}

}  // namespace shipland::components
