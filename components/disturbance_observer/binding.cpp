// disturbance_observer (air side): the observer role bound to DDS. From QuadrotorState,
// VesselState and the unsaturated command U0 held over the last step, it publishes the
// estimate of the lumped disturbance D (13) as DisturbanceEstimate.
#include <spdlog/spdlog.h>

#include <optional>

#include "shipland/components/bindings.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/sim/roles.hpp"

namespace components = shipland::components;
namespace core = shipland::core;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;
namespace topics = shipland::dds::topics;

namespace shipland::components {

int BindDisturbanceObserver(components::Component& c) {
  const sim::Scenario& s = c.scenario();
  sim::ObserverRole observer(s);
  auto& quad_in = c.In<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState);
  auto& vessel_in = c.In<msg::VesselStatePubSubType>(topics::kVesselState);
  auto& command_in = c.In<msg::ControlCommandPubSubType>(topics::kControlCommand);
  auto& estimate_out = c.Out<msg::DisturbanceEstimatePubSubType>(topics::kDisturbanceEstimate);
  if (!c.Start()) return 1;

  auto U0_of = [&](const sdds::Received<msg::ControlCommand>& r) {
    command_in.MarkUsed(r);
    return sdds::ControlOutputFromMsg(r.sample).U0;
  };

  spdlog::info("{} mode, {} steps, L = [{}, {}, {}, {}]", c.mode(), c.steps(), s.observer.L[0],
               s.observer.L[1], s.observer.L[2], s.observer.L[3]);
  bool ok = false;
  if (c.lockstep()) {
    ok = c.RunLockstep(observer, [&](std::int64_t, const sim::StepSamples& out) {
      msg::DisturbanceEstimate m = sdds::EstimateMsgOf(*out.estimate);
      estimate_out.Publish(m);
      return true;
    });
  } else {
    // Every QuadrotorState in order, with the command the role assumes the plant held over
    // the step that led to it (ObserverRole::AssumedU0).
    ok = c.RunTriggered(quad_in, [&](const sdds::Received<msg::QuadrotorState>& q) {
      const sim::QuadrotorSample qs = sdds::QuadrotorSampleFromMsg(q.sample);
      std::optional<core::Vec4> held, newest;
      if (qs.command_k != sim::kNoCommand && !qs.autopilot_hold) {
        if (const auto r = command_in.AtSeq(q.sample.command_seq())) {
          held = U0_of(*r);
        } else if (const auto r = command_in.Latest()) {
          newest = U0_of(*r);
        }
      }
      const auto v = vessel_in.Latest();
      const auto e = observer.StepRealtime(
          qs, sdds::VesselKinematicsFromMsg(v->sample),
          observer.AssumedU0(qs, held ? &*held : nullptr, newest ? &*newest : nullptr));
      if (!e) return true;  // a repeated or out-of-order state
      quad_in.MarkUsed(q);
      vessel_in.MarkUsed(*v);
      msg::DisturbanceEstimate m = sdds::EstimateMsgOf(*e);
      estimate_out.Publish(m);
      return true;
    });
  }
  return c.End(ok);
}

}  // namespace shipland::components
