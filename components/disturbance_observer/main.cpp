// disturbance_observer (air side): the observer (13) of the lumped disturbance D, from the two
// vehicles' states and the unsaturated command U0 held over the last step.
#include <spdlog/spdlog.h>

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

int Run(components::Component& c) {
  const sim::Scenario& s = c.scenario();
  auto& quad_in = c.Input<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState);
  auto& vessel_in = c.Input<msg::VesselStatePubSubType>(topics::kVesselState);
  auto& command_in = c.Input<msg::ControlCommandPubSubType>(topics::kControlCommand);
  auto& estimate_out =
      c.Output<msg::DisturbanceEstimatePubSubType>(topics::kDisturbanceEstimate, 1);
  if (!c.Start()) return 1;

  core::DisturbanceObserver observer(s.observer);
  const std::int64_t steps = s.ControlSteps();
  auto estimate = [&](const msg::QuadrotorState& q, const msg::VesselState& v, bool first,
                      const core::Vec4& U0_prev, double dt) {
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
      const core::Vec4 U0_prev =
          k == 0 ? core::Vec4::Zero()
                 : sdds::ControlOutputFromMsg(command_in.mailbox().Latest()->sample).U0;
      estimate(q->sample, v->sample, k == 0, U0_prev, s.sim.control_dt_s);
    }
  } else {
    std::uint64_t seen = 0;
    double t_prev = 0.0;
    bool first = true;
    for (;;) {
      if (!c.WaitUntil([&] { return quad_in.mailbox().version() != seen && vessel_in.heard(); },
                       "a new QuadrotorState")) {
        return components::Component::StopRequested() ? 0 : 1;
      }
      seen = quad_in.mailbox().version();
      const auto q = quad_in.mailbox().Latest();
      const auto v = vessel_in.mailbox().Latest();
      const auto cmd = command_in.mailbox().Latest();
      const double t = q->sample.stamp().sim_time_s();
      const double dt = t - t_prev;
      if (!first && dt <= 0.0) continue;  // a repeated or out-of-order state
      const core::Vec4 U0_prev =
          cmd ? sdds::ControlOutputFromMsg(cmd->sample).U0 : core::Vec4::Zero();
      estimate(q->sample, v->sample, first, U0_prev, dt);
      first = false;
      t_prev = t;
      if (static_cast<std::int64_t>(q->sample.stamp().seq()) >= steps) break;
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
