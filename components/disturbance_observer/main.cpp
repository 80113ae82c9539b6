// disturbance_observer (air side): the observer (13) of the lumped disturbance D, from the two
// vehicles' states and the unsaturated command U0 held over the last step.
#include <spdlog/spdlog.h>

#include <deque>
#include <map>
#include <mutex>

#include "shipland/components/component.hpp"
#include "shipland/components/loop.hpp"
#include "shipland/core/observer.hpp"
#include "shipland/dds/conversions.hpp"

namespace core = shipland::core;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;
namespace components = shipland::components;
namespace topics = shipland::dds::topics;

namespace {

constexpr std::uint64_t kNoCommand = ~std::uint64_t{0};  // see QuadrotorState.command_seq

int Run(components::Component& c) {
  const sim::Scenario& s = c.scenario();
  // Realtime: every QuadrotorState, in order, gives an estimate (the observer integrates each
  // step even when woken late); the vessel's state and the commands are read alongside it and
  // need not wake the loop.
  components::Backlog<msg::QuadrotorState> states;
  auto& quad_in = c.Input<msg::QuadrotorStatePubSubType>(
      topics::kQuadrotorState, [&](const sdds::Received<msg::QuadrotorState>& r) {
        if (!c.lockstep()) states.Push(r);
      });
  auto& vessel_in =
      c.Input<msg::VesselStatePubSubType>(topics::kVesselState, nullptr, c.lockstep());
  // Realtime: the recent commands by seq, so that the observer integrates with the command
  // the plant actually held (QuadrotorState.command_seq), not merely the newest.
  std::mutex recent_mutex;
  std::map<std::uint64_t, sdds::Received<msg::ControlCommand>> recent;
  auto& command_in = c.Input<msg::ControlCommandPubSubType>(
      topics::kControlCommand,
      [&](const sdds::Received<msg::ControlCommand>& r) {
        std::lock_guard<std::mutex> lock(recent_mutex);
        recent[r.sample.stamp().seq()] = r;
        while (recent.size() > 4096) recent.erase(recent.begin());
      },
      c.lockstep());
  auto& estimate_out =
      c.Output<msg::DisturbanceEstimatePubSubType>(topics::kDisturbanceEstimate, 1);
  if (!c.Start()) return 1;

  core::DisturbanceObserver observer(s.observer);
  const std::int64_t steps = s.ControlSteps();
  auto estimate = [&](const sdds::Received<msg::QuadrotorState>& qr,
                      const sdds::Received<msg::VesselState>& vr, bool first,
                      const core::Vec4& U0_prev, double dt) {
    quad_in.MarkUsed(qr);
    vessel_in.MarkUsed(vr);
    const msg::QuadrotorState& q = qr.sample;
    const msg::VesselState& v = vr.sample;
    const core::RelativeState rel = core::ComputeRelative(
        s.quadrotor, sdds::QuadrotorStateFromMsg(q), sdds::VesselKinematicsFromMsg(v));
    if (first) {
      observer.Reset(rel);
    } else {
      observer.Update(rel, U0_prev, dt);
    }
    msg::DisturbanceEstimate m = sdds::ToMsg(observer.Dhat(), observer.z());
    sdds::StampNow(m.stamp(), q.stamp().seq(), q.stamp().sim_time_s());
    estimate_out.Publish(m);
  };

  spdlog::info("{} mode, {} steps, L = [{}, {}, {}, {}]", c.mode(), steps, s.observer.L[0],
               s.observer.L[1], s.observer.L[2], s.observer.L[3]);
  if (c.lockstep()) {
    for (std::int64_t k = 0; k <= steps; ++k) {
      const bool ok = c.WaitUntil(
          [&] {
            return components::LatestSeq(quad_in) >= k && components::LatestSeq(vessel_in) >= k &&
                   (k == 0 || components::LatestSeq(command_in) >= k - 1);
          },
          "the states of step " + std::to_string(k));
      if (!ok) return 1;
      const auto q = quad_in.mailbox().Latest();
      const auto v = vessel_in.mailbox().Latest();
      core::Vec4 U0_prev = core::Vec4::Zero();
      if (k > 0) {
        const auto cmd = command_in.mailbox().Latest();
        command_in.MarkUsed(*cmd);
        U0_prev = sdds::ControlOutputFromMsg(cmd->sample).U0;
      }
      estimate(*q, *v, k == 0, U0_prev, s.sim.control_dt_s);
    }
  } else {
    double t_prev = 0.0;
    // What the plant holds before the first command: hover thrust, no torque.
    const core::Vec4 hover_U(s.quadrotor.gravity_mps2, 0.0, 0.0, 0.0);
    bool first = true, done = false;
    std::deque<sdds::Received<msg::QuadrotorState>> batch;
    while (!done) {
      if (!c.WaitUntil([&] { return !states.empty() && vessel_in.heard(); },
                       "a new QuadrotorState")) {
        return components::Component::StopRequested() ? 0 : 1;
      }
      states.TakeAll(batch);
      const auto v = vessel_in.mailbox().Latest();
      for (const auto& q : batch) {
        const double t = q.sample.stamp().sim_time_s();
        const double dt = t - t_prev;
        if (!first && dt <= 0.0) continue;  // a repeated or out-of-order state
        core::Vec4 U0_prev = hover_U;
        if (q.sample.command_seq() != kNoCommand) {
          std::lock_guard<std::mutex> lock(recent_mutex);
          const auto it = recent.find(q.sample.command_seq());
          if (it != recent.end()) {
            command_in.MarkUsed(it->second);
            U0_prev = sdds::ControlOutputFromMsg(it->second.sample).U0;
          } else if (const auto cmd = command_in.mailbox().Latest()) {
            command_in.MarkUsed(*cmd);
            U0_prev = sdds::ControlOutputFromMsg(cmd->sample).U0;  // not seen yet: the newest
          }
        }
        estimate(q, *v, first, U0_prev, dt);
        first = false;
        t_prev = t;
        if (static_cast<std::int64_t>(q.sample.stamp().seq()) >= steps) done = true;
      }
    }
    if (states.dropped() > 0) {
      spdlog::warn("{} states dropped: the observer fell more than 1000 steps behind",
                   states.dropped());
    }
  }
  c.Finish();
  spdlog::info("done");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return components::RunComponent(
      argc, argv, "disturbance_observer",
      "Air side: the nonlinear disturbance observer (13), publishing DisturbanceEstimate", Run);
}
