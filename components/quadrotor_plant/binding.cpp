// quadrotor_plant (air side, stands in for the vehicle): the plant role bound to DDS. It
// publishes QuadrotorState (with its simulation truth) for every step and integrates the
// ControlCommand it holds over each control period; in realtime the role's command watch decides
// when the vehicle's own hold flies instead (sim/roles.hpp).
#include <spdlog/spdlog.h>

#include "shipland/components/bindings.hpp"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/latency_histogram.hpp"
#include "shipland/sim/roles.hpp"

namespace core = shipland::core;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;
namespace topics = shipland::dds::topics;

namespace shipland::components {

namespace {

using CommandIn = Input<msg::ControlCommandPubSubType>;
using VesselIn = Input<msg::VesselStatePubSubType>;

// Latency from a QuadrotorState's publish to this process receiving the command computed from
// it, both on this host's steady clock, over the whole run (the histogram of
// dds/latency_histogram.hpp: quantiles within one bucket, the exact max): figures of the final
// ComponentStatus (`shipland bench` reads them from the recording), and a log line for people.
void ReportLatency(Component& c, const sdds::LatencyWindow& w) {
  if (w.total == 0) return;
  c.SetFigure("state_to_command_commands", static_cast<double>(w.total));
  c.SetFigure("state_to_command_p50_us", sdds::LatencyQuantileUs(w.counts, 0.5, w.max_us));
  c.SetFigure("state_to_command_p99_us", sdds::LatencyQuantileUs(w.counts, 0.99, w.max_us));
  c.SetFigure("state_to_command_max_us", w.max_us);
  spdlog::info(
      "state->command latency over {} commands: p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us",
      w.total, sdds::LatencyQuantileUs(w.counts, 0.5, w.max_us),
      sdds::LatencyQuantileUs(w.counts, 0.99, w.max_us), w.max_us);
}

struct Plant {
  Component& c;
  sim::QuadrotorPlantRole role;
  sdds::SampleWriter<msg::QuadrotorState>& state_out;
  CommandIn& command;
  // quadrotor.gear: the deck the gear meets, and the touchdown once it happens.
  VesselIn* vessel;
  sdds::SampleWriter<msg::Touchdown>* touchdown_out;
  sdds::LatencyHistogram latency;
  std::uint64_t deck_seq = ~std::uint64_t{0};

  void Publish(std::int64_t k) { Send(role.Output(k)); }
  void Send(const sim::QuadrotorSample& q) {
    msg::QuadrotorState m = sdds::StateMsgOf(q);  // with the simulation truth
    state_out.Publish(m);
    if (q.touchdown && touchdown_out != nullptr) {
      msg::Touchdown t = sdds::TouchdownMsgOf(*q.touchdown);
      t.publish_system_ns(sdds::SystemNowNs());
      touchdown_out->Publish(t);
      // For the monitor, which reads ComponentStatus alone.
      c.SetFigure("touchdown_t_s", q.touchdown->t_s);
      c.SetFigure("touchdown_sink_mps", q.touchdown->sink_speed_mps);
      c.SetFigure("touchdown_within_limits", q.touchdown->within_limits() ? 1.0 : 0.0);
      spdlog::info("touchdown at t = {:.3f} s: sink {:.3f} m/s, miss {:.3f} m, {}",
                   q.touchdown->t_s, q.touchdown->sink_speed_mps, q.touchdown->miss_distance_m,
                   q.touchdown->within_limits() ? "within landing.limits"
                                                : "outside: " + q.touchdown->outside);
    }
  }
  // Realtime: the newest vessel sample is the deck from step n on.
  void SeeDeck(std::int64_t n) {
    const auto v = vessel != nullptr ? vessel->Latest() : std::nullopt;
    if (!v || v->sample.stamp().seq() == deck_seq) return;
    vessel->MarkUsed(*v);
    deck_seq = v->sample.stamp().seq();
    role.SeeDeck(sdds::VesselSampleFromMsg(v->sample), sim::StepTime(c.scenario(), n));
  }
  core::QuadrotorInput Take(const CommandIn::Received& r) {
    command.MarkUsed(r);
    latency.Record(r.receive_steady_ns - r.sample.state_publish_steady_ns(), false);
    return sdds::QuadrotorInputFromMsg(r.sample);
  }
  bool Finite(std::int64_t n) {
    if (role.finite()) return true;
    spdlog::error("the plant's state is not finite after step {} (t = {} s): stopping", n,
                  sim::StepTime(c.scenario(), n + 1));
    return false;
  }

  // Lockstep: the role's step on the command of the step before.
  bool Lockstep() {
    return c.RunLockstep(role, [&](std::int64_t n, const sim::StepSamples& out) {
      if (n > 0) {
        const auto cmd = command.Latest();  // the one the step used (checked by the runtime)
        latency.Record(cmd->receive_steady_ns - cmd->sample.state_publish_steady_ns(), false);
        if (!Finite(n - 1)) return false;
      }
      Send(*out.quadrotor);
      return true;
    });
  }

  // Realtime: state n, then step n -> n+1 with what the role's command watch chooses. After a
  // stall the steps that are past are integrated without publishing.
  bool Realtime() {
    auto advance = [&](std::int64_t n) {
      SeeDeck(n);
      const auto cmd = command.Latest();
      if (cmd && static_cast<std::int64_t>(cmd->sample.stamp().seq()) != role.held_command()) {
        role.Take(static_cast<std::int64_t>(cmd->sample.stamp().seq()), Take(*cmd),
                  static_cast<double>(cmd->receive_steady_ns) * 1e-9);
      }
      const auto w = role.AdvanceWatched(n, static_cast<double>(sdds::SteadyNowNs()) * 1e-9);
      using Change = sim::QuadrotorPlantRole::Watch::Change;
      if (w.change == Change::kEngaged) {
        spdlog::warn(
            "no fresh command for {:.3f} s (failsafe.plant_command_timeout_s) at step {}: the "
            "autopilot holds",
            w.command_age_s, n);
      } else if (w.change == Change::kReleased) {
        spdlog::info("commands are back at step {}: following ControlCommand {}", n,
                     role.held_command());
      }
      return Finite(n);
    };
    const bool ok = c.RunPaced(
        [&](std::int64_t n) {
          Publish(n);
          return n < c.steps() ? advance(n) : true;
        },
        true, advance);
    c.SetFigure("autopilot_hold_engagements", static_cast<double>(role.hold_engagements()));
    c.SetFigure("autopilot_hold_steps", static_cast<double>(role.hold_steps()));
    return ok;
  }
};

}  // namespace

int BindQuadrotorPlant(Component& c) {
  const bool gear = c.scenario().gear.on;
  Plant p{c,
          sim::QuadrotorPlantRole(c.scenario()),
          c.Out<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState),
          c.In<msg::ControlCommandPubSubType>(topics::kControlCommand),
          gear ? &c.In<msg::VesselStatePubSubType>(topics::kVesselState) : nullptr,
          gear ? &c.EventOut<msg::TouchdownPubSubType>(topics::kTouchdown,
                                                       topics::kTouchdownWriterProfile)
               : nullptr,
          {}};
  if (!c.Start()) return 1;
  spdlog::info("{} mode, {} steps of {} s (plant step {} s, seed {})", c.mode(), c.steps(),
               c.scenario().sim.control_dt_s, c.scenario().sim.plant_dt_s, c.scenario().sim.seed);
  const bool ok = c.lockstep() ? p.Lockstep() : p.Realtime();
  if (ok) ReportLatency(c, p.latency.Drain());
  return c.End(ok);
}

}  // namespace shipland::components
