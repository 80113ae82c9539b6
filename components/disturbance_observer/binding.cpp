// disturbance_observer (air side): the observer role bound to DDS. From QuadrotorState,
// VesselState and the unsaturated command U0 held over the last step, it publishes the
// estimate of the lumped disturbance D (13) as DisturbanceEstimate.
#include <spdlog/spdlog.h>

#include <chrono>

#include "shipland/components/bindings.hpp"
#include "shipland/components/seq_join.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/sim/roles.hpp"

namespace components = shipland::components;
namespace core = shipland::core;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;
namespace topics = shipland::dds::topics;

namespace shipland::components {

namespace {

using QuadIn = Input<msg::QuadrotorStatePubSubType>;
using VesselIn = Input<msg::VesselStatePubSubType>;
using CommandIn = Input<msg::ControlCommandPubSubType>;

// Realtime: on each command as it arrives, the estimate of the state it answers (with the
// command the role assumes the plant held into that state, ObserverRole::AssumedU0) and the
// prediction of the next step under it; a command that overtook its state waits for it
// (SeqJoin). Done once the last state is stepped, or once the last state has waited a failsafe
// command timeout for a command answering it (the controller is gone).
bool Realtime(Component& c, sim::ObserverRole& observer, QuadIn& quad_in, VesselIn& vessel_in,
              CommandIn& command_in, sdds::SampleWriter<msg::DisturbanceEstimate>& estimate_out) {
  auto U0_of = [&observer](const CommandIn::Received& r) {
    return observer.InputOf(sdds::ControlOutputFromMsg(r.sample));
  };
  SeqJoin<CommandIn, QuadIn> join(command_in, quad_in);
  auto answers = [](const msg::ControlCommand& m) { return m.stamp().seq(); };
  auto step = [&](const CommandIn::Received& r, const QuadIn::Received& q) {
    const sim::QuadrotorSample qs = sdds::QuadrotorSampleFromMsg(q.sample);
    const auto held = command_in.AtSeq(q.sample.command_seq());
    const auto newest = command_in.Latest();
    const core::Vec4 held_U0 = held ? U0_of(*held) : core::Vec4::Zero();
    const core::Vec4 newest_U0 = newest ? U0_of(*newest) : core::Vec4::Zero();
    const auto v = vessel_in.Latest();
    const auto e = observer.StepRealtime(
        qs, sdds::VesselKinematicsFromMsg(v->sample),
        observer.AssumedU0(qs, held ? &held_U0 : nullptr, newest ? &newest_U0 : nullptr), U0_of(r),
        static_cast<std::int64_t>(r.sample.stamp().seq()));
    if (!e) return;  // a repeated or out-of-order state
    quad_in.MarkUsed(q);
    vessel_in.MarkUsed(*v);
    msg::DisturbanceEstimate m = sdds::EstimateMsgOf(*e);
    estimate_out.Publish(m);
    c.Answered(e->k);
  };
  const double last_wait_s = c.scenario().failsafe.plant_command_timeout_s;
  const auto tick = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(c.scenario().sim.control_dt_s));
  return c.RunWoken(
      [&] {
        join.Drain(answers, step);
        return c.AnswersEnd(quad_in.View(), quad_in.topic(), last_wait_s);
      },
      tick);
}

}  // namespace

int BindDisturbanceObserver(components::Component& c) {
  const sim::Scenario& s = c.scenario();
  sim::ObserverRole observer(s);
  auto& quad_in = c.In<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState);
  auto& vessel_in = c.In<msg::VesselStatePubSubType>(topics::kVesselState);
  auto& command_in = c.In<msg::ControlCommandPubSubType>(topics::kControlCommand);
  auto& estimate_out = c.Out<msg::DisturbanceEstimatePubSubType>(topics::kDisturbanceEstimate);
  c.TransfersStateOf(observer);
  if (!c.Start()) return 1;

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
    ok = Realtime(c, observer, quad_in, vessel_in, command_in, estimate_out);
  }
  return c.End(ok);
}

}  // namespace shipland::components
