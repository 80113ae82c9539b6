// landing_controller (air side): the controller role bound to DDS. From QuadrotorState,
// VesselState and DisturbanceEstimate it publishes ControlCommand (U0, U, which inputs
// saturated, F_total and M) and LandingStatus.
#include <spdlog/spdlog.h>

#include "shipland/components/bindings.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/sim/roles.hpp"

namespace components = shipland::components;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;
namespace topics = shipland::dds::topics;

namespace {}  // namespace

namespace shipland::components {

int BindLandingController(components::Component& c) {
  sim::ControllerRole controller(c.scenario());
  auto& quad_in = c.In<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState);
  auto& vessel_in = c.In<msg::VesselStatePubSubType>(topics::kVesselState);
  auto& estimate_in = c.In<msg::DisturbanceEstimatePubSubType>(topics::kDisturbanceEstimate);
  auto& command_out = c.Out<msg::ControlCommandPubSubType>(topics::kControlCommand);
  auto& status_out = c.Out<msg::LandingStatusPubSubType>(topics::kLandingStatus);
  if (!c.Start()) return 1;

  auto command = [&](const sdds::Received<msg::QuadrotorState>& q,
                     const sdds::Received<msg::VesselState>& v,
                     const sdds::Received<msg::DisturbanceEstimate>& e) {
    quad_in.MarkUsed(q);
    vessel_in.MarkUsed(v);
    estimate_in.MarkUsed(e);
    const sim::CommandSample out =
        controller.Step(sdds::QuadrotorSampleFromMsg(q.sample),
                        sdds::VesselKinematicsFromMsg(v.sample), sdds::DhatFromMsg(e.sample));
    msg::ControlCommand m = sdds::CommandMsgOf(out);
    m.state_publish_steady_ns(q.sample.stamp().publish_steady_ns());
    command_out.Publish(m);
    msg::LandingStatus st = sdds::StatusMsgOf(out);
    st.stamp(m.stamp());
    status_out.Publish(st);
    return true;
  };

  spdlog::info("{} mode, {} steps", c.mode(), c.steps());
  bool ok = false;
  if (c.lockstep()) {
    // Command n from the states and the estimate of step n.
    ok = c.RunLockstep([&](std::int64_t) {
      return command(*quad_in.Latest(), *vessel_in.Latest(), *estimate_in.Latest());
    });
  } else {
    // Every estimate in order, with the QuadrotorState it was computed from (same seq) where
    // that is still at hand.
    ok = c.RunTriggered(estimate_in, [&](const sdds::Received<msg::DisturbanceEstimate>& e) {
      auto q = quad_in.AtSeq(e.sample.stamp().seq());
      if (!q) q = quad_in.Latest();
      return command(*q, *vessel_in.Latest(), e);
    });
  }
  if (!ok) return 1;
  c.Finish();
  spdlog::info("done");
  return 0;
}

}  // namespace shipland::components
