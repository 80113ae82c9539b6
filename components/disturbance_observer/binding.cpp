// disturbance_observer (air side): the observer role bound to DDS. From QuadrotorState,
// VesselState and the unsaturated command U0 held over the last step, it publishes the
// estimate of the lumped disturbance D (13) as DisturbanceEstimate.
#include <spdlog/spdlog.h>

#include "shipland/components/bindings.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/sim/roles.hpp"

namespace components = shipland::components;
namespace core = shipland::core;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;
namespace topics = shipland::dds::topics;

namespace {}  // namespace

namespace shipland::components {

int BindDisturbanceObserver(components::Component& c) {
  const sim::Scenario& s = c.scenario();
  sim::ObserverRole observer(s);
  auto& quad_in = c.In<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState);
  auto& vessel_in = c.In<msg::VesselStatePubSubType>(topics::kVesselState);
  auto& command_in = c.In<msg::ControlCommandPubSubType>(topics::kControlCommand);
  auto& estimate_out = c.Out<msg::DisturbanceEstimatePubSubType>(topics::kDisturbanceEstimate);
  if (!c.Start()) return 1;

  auto estimate = [&](const sdds::Received<msg::QuadrotorState>& q,
                      const sdds::Received<msg::VesselState>& v, const core::Vec4& U0_prev,
                      double dt) {
    quad_in.MarkUsed(q);
    vessel_in.MarkUsed(v);
    const sim::EstimateSample e =
        observer.Step(sdds::QuadrotorSampleFromMsg(q.sample),
                      sdds::VesselKinematicsFromMsg(v.sample), U0_prev, dt);
    msg::DisturbanceEstimate m = sdds::EstimateMsgOf(e);
    estimate_out.Publish(m);
  };
  auto U0_of = [&](const sdds::Received<msg::ControlCommand>& r) {
    command_in.MarkUsed(r);
    return sdds::ControlOutputFromMsg(r.sample).U0;
  };

  spdlog::info("{} mode, {} steps, L = [{}, {}, {}, {}]", c.mode(), c.steps(), s.observer.L[0],
               s.observer.L[1], s.observer.L[2], s.observer.L[3]);
  bool ok = false;
  if (c.lockstep()) {
    // Estimate n from the states of step n and the command of step n - 1.
    ok = c.RunLockstep([&](std::int64_t n) {
      const core::Vec4 U0_prev = n > 0 ? U0_of(*command_in.Latest()) : core::Vec4::Zero();
      estimate(*quad_in.Latest(), *vessel_in.Latest(), U0_prev, s.sim.control_dt_s);
      return true;
    });
  } else {
    // Every QuadrotorState in order, integrated with the command the plant actually held
    // over the step that led to it (QuadrotorState.command_seq).
    double t_prev = 0.0;
    bool first = true;
    ok = c.RunTriggered(quad_in, [&](const sdds::Received<msg::QuadrotorState>& q) {
      const double t = q.sample.stamp().sim_time_s();
      if (!first && t - t_prev <= 0.0) return true;  // a repeated or out-of-order state
      // Under the vehicle's own hold the command is not what was applied: hover is the
      // nearest the observer knows.
      core::Vec4 U0_prev = sim::HoverU(s);
      if (q.sample.command_seq() != sdds::kNoCommandSeq && !q.sample.autopilot_hold()) {
        if (const auto held = command_in.AtSeq(q.sample.command_seq())) {
          U0_prev = U0_of(*held);
        } else if (const auto newest = command_in.Latest()) {
          U0_prev = U0_of(*newest);  // not seen yet: the newest
        }
      }
      estimate(q, *vessel_in.Latest(), U0_prev, t - t_prev);
      first = false;
      t_prev = t;
      return true;
    });
  }
  if (!ok) return 1;
  c.Finish();
  spdlog::info("done");
  return 0;
}

}  // namespace shipland::components
