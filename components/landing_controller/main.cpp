// landing_controller (air side): the backstepping law (16)-(27) with saturation (10),
// publishing ControlCommand (U0, U, which inputs saturated, F_total and M) and LandingStatus.
#include <spdlog/spdlog.h>

#include <cmath>
#include <deque>
#include <map>
#include <mutex>
#include <optional>

#include "shipland/components/component.hpp"
#include "shipland/components/loop.hpp"
#include "shipland/core/controller.hpp"
#include "shipland/dds/conversions.hpp"

namespace core = shipland::core;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;
namespace components = shipland::components;
namespace topics = shipland::dds::topics;

namespace {

constexpr double kTouchdownBand_m = 0.05;

int Run(components::Component& c) {
  const sim::Scenario& s = c.scenario();
  // Realtime: every estimate, in order, gives a command, from the QuadrotorState it was
  // computed from (same seq, kept by a tap) when that is still at hand; the states are read
  // alongside the estimates and need not wake the loop.
  std::mutex recent_mutex;
  std::map<std::uint64_t, sdds::Received<msg::QuadrotorState>> recent;
  auto& quad_in = c.Input<msg::QuadrotorStatePubSubType>(
      topics::kQuadrotorState,
      [&](const sdds::Received<msg::QuadrotorState>& r) {
        if (c.lockstep()) return;
        std::lock_guard<std::mutex> lock(recent_mutex);
        recent[r.sample.stamp().seq()] = r;
        while (recent.size() > 1000) recent.erase(recent.begin());
      },
      c.lockstep());
  auto& vessel_in =
      c.Input<msg::VesselStatePubSubType>(topics::kVesselState, nullptr, c.lockstep());
  components::Backlog<msg::DisturbanceEstimate> estimates;
  auto& estimate_in = c.Input<msg::DisturbanceEstimatePubSubType>(
      topics::kDisturbanceEstimate, [&](const sdds::Received<msg::DisturbanceEstimate>& r) {
        if (!c.lockstep()) estimates.Push(r);
      });
  // Read by the plant and the observer, and in lockstep by the vessel too.
  auto& command_out =
      c.Output<msg::ControlCommandPubSubType>(topics::kControlCommand, c.lockstep() ? 3 : 2);
  auto& status_out = c.Output<msg::LandingStatusPubSubType>(topics::kLandingStatus, 0);
  if (!c.Start()) return 1;

  core::BacksteppingController controller(s.controller);
  const std::int64_t steps = s.ControlSteps();
  auto command = [&](const sdds::Received<msg::QuadrotorState>& qr,
                     const sdds::Received<msg::VesselState>& vr,
                     const sdds::Received<msg::DisturbanceEstimate>& er) {
    quad_in.MarkUsed(qr);
    vessel_in.MarkUsed(vr);
    estimate_in.MarkUsed(er);
    const msg::QuadrotorState& q = qr.sample;
    const msg::VesselState& v = vr.sample;
    const msg::DisturbanceEstimate& e = er.sample;
    const core::QuadrotorState x1 = sdds::QuadrotorStateFromMsg(q);
    const core::RelativeState rel =
        core::ComputeRelative(s.quadrotor, x1, sdds::VesselKinematicsFromMsg(v));
    const core::ControlOutput out = controller.Compute(rel, sdds::DhatFromMsg(e), s.reference);
    const core::QuadrotorInput in = core::ThrustTorqueFromInput(s.quadrotor, x1.eta_rad, out.U);
    msg::ControlCommand m = sdds::ToMsg(out, in);
    m.state_publish_steady_ns(q.stamp().publish_steady_ns());
    sdds::StampNow(m.stamp(), q.stamp().seq(), q.stamp().sim_time_s());
    command_out.Publish(m);
    msg::LandingStatus st;
    for (int i = 0; i < 4; ++i) {
      st.e1()[i] = rel.e1[i];
      st.e2()[i] = rel.e2[i];
    }
    st.within_touchdown_band(std::abs(rel.e1[0]) < kTouchdownBand_m);
    st.stamp(m.stamp());
    status_out.Publish(st);
  };

  spdlog::info("{} mode, {} steps", c.mode(), steps);
  if (c.lockstep()) {
    for (std::int64_t k = 0; k <= steps; ++k) {
      const bool ok = c.WaitUntil(
          [&] {
            return components::LatestSeq(quad_in) >= k && components::LatestSeq(vessel_in) >= k &&
                   components::LatestSeq(estimate_in) >= k;
          },
          "the states and estimate of step " + std::to_string(k));
      if (!ok) return 1;
      command(*quad_in.mailbox().Latest(), *vessel_in.mailbox().Latest(),
              *estimate_in.mailbox().Latest());
    }
  } else {
    std::deque<sdds::Received<msg::DisturbanceEstimate>> batch;
    bool done = false;
    while (!done) {
      if (!c.WaitUntil([&] { return !estimates.empty() && quad_in.heard() && vessel_in.heard(); },
                       "a new DisturbanceEstimate")) {
        return components::Component::StopRequested() ? 0 : 1;
      }
      estimates.TakeAll(batch);
      const auto v = vessel_in.mailbox().Latest();
      for (const auto& e : batch) {
        std::optional<sdds::Received<msg::QuadrotorState>> q;
        {
          std::lock_guard<std::mutex> lock(recent_mutex);
          const auto it = recent.find(e.sample.stamp().seq());
          if (it != recent.end()) q = it->second;
        }
        if (!q) q = quad_in.mailbox().Latest();
        command(*q, *v, e);
        if (static_cast<std::int64_t>(e.sample.stamp().seq()) >= steps) done = true;
      }
    }
    if (estimates.dropped() > 0) {
      spdlog::warn("{} estimates dropped: the controller fell more than 1000 steps behind",
                   estimates.dropped());
    }
  }
  c.Finish();
  spdlog::info("done");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return components::RunComponent(
      argc, argv, "landing_controller",
      "Air side: the saturated backstepping landing law (16)-(27), publishing ControlCommand", Run);
}
