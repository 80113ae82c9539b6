// landing_controller (air side): the controller role bound to DDS. From QuadrotorState,
// VesselState and DisturbanceEstimate it publishes ControlCommand (U0, U, which inputs
// saturated, F_total and M) and LandingStatus.
#include <spdlog/spdlog.h>

#include <cmath>
#include <deque>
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

namespace {}  // namespace

namespace shipland::components {

int BindLandingController(components::Component& c) {
  const sim::Scenario& s = c.scenario();
  sim::ControllerRole controller(s);
  auto& quad_in = c.In<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState);
  auto& vessel_in = c.In<msg::VesselStatePubSubType>(topics::kVesselState);
  auto& estimate_in = c.In<msg::DisturbanceEstimatePubSubType>(topics::kDisturbanceEstimate);
  auto& command_out = c.Out<msg::ControlCommandPubSubType>(topics::kControlCommand);
  auto& status_out = c.Out<msg::LandingStatusPubSubType>(topics::kLandingStatus);
  if (!c.Start()) return 1;

  std::int64_t last_vessel_seq = -1, last_seq = -1, transitions = 0, not_finite = 0;
  std::int64_t diverged_at = -1;
  std::string diverged_why;
  double time_in_mode[4] = {0, 0, 0, 0};
  double last_now_s = -1.0;
  const double t0_s = static_cast<double>(sdds::SteadyNowNs()) * 1e-9;
  // One command for quadrotor state q, with the newest valid vessel state and estimate e
  // (none where the estimate did not come), the failsafe ladder seeing views measured now.
  auto command = [&](const sdds::Received<msg::QuadrotorState>& q,
                     const sdds::Received<msg::VesselState>& v,
                     const sdds::Received<msg::DisturbanceEstimate>* e, double now_s,
                     const sim::FlightModeLadder::Views& views) {
    quad_in.MarkUsed(q);
    vessel_in.MarkUsed(v);
    if (e != nullptr) estimate_in.MarkUsed(*e);
    const sim::QuadrotorSample qs = sdds::QuadrotorSampleFromMsg(q.sample);
    const core::VesselKinematics vk = sdds::VesselKinematicsFromMsg(v.sample);
    const core::Vec4 Dhat = e != nullptr ? sdds::DhatFromMsg(e->sample) : core::Vec4::Zero();
    sim::ControllerRole::Inputs in;
    in.now_s = now_s;
    in.views = views;
    in.q = &qs;
    in.vessel = &vk;
    const auto vseq = static_cast<std::int64_t>(v.sample.stamp().seq());
    in.vessel_new = vseq != last_vessel_seq;
    last_vessel_seq = vseq;
    in.Dhat = e != nullptr ? &Dhat : nullptr;
    if (last_now_s >= 0) time_in_mode[static_cast<int>(controller.mode())] += now_s - last_now_s;
    last_now_s = now_s;
    std::optional<sim::ModeTransition> t;
    const sim::CommandSample out = controller.Step(in, &t);
    if (t && t->cause.rfind("diverged", 0) == 0 && diverged_at < 0) {
      diverged_at = qs.k;
      diverged_why = t->cause;
      spdlog::error("the loop diverged at step {} (t = {:.3f} s): {}; flying ABORT", qs.k, qs.t_s,
                    t->cause);
    }
    if (t) {
      ++transitions;
      spdlog::log(t->to > t->from ? spdlog::level::warn : spdlog::level::info,
                  "{} -> {} at step {} (t = {:.3f} s, {:.3f} s into the loop): {}",
                  sim::ToString(t->from), sim::ToString(t->to), qs.k, qs.t_s, now_s - t0_s,
                  t->cause);
    }
    last_seq = qs.k;
    if (!out.control.U.allFinite() || !out.control.U0.allFinite() ||
        !std::isfinite(out.input.F_total_N) || !out.input.M_B_Nm.allFinite()) {
      if (not_finite++ == 0) {
        spdlog::error("step {}: the law gave a non-finite command: not sent", qs.k);
      }
      return;
    }
    msg::ControlCommand m = sdds::CommandMsgOf(out);
    m.state_publish_steady_ns(q.sample.stamp().publish_steady_ns());
    command_out.Publish(m);
    msg::LandingStatus st = sdds::StatusMsgOf(out);
    st.stamp(m.stamp());
    st.vessel_seq(v.sample.stamp().seq());
    st.estimate_seq(e != nullptr ? e->sample.stamp().seq() : sdds::kNoCommandSeq);
    status_out.Publish(st);
  };

  spdlog::info("{} mode, {} steps", c.mode(), c.steps());
  bool ok = false;
  if (c.lockstep()) {
    // Command n from the states and the estimate of step n: nothing is ever stale.
    ok = c.RunLockstep([&](std::int64_t n) {
      const auto e = *estimate_in.Latest();
      command(*quad_in.Latest(), *vessel_in.Latest(), &e, sim::StepTime(s, n),
              sim::ControllerRole::FreshViews(n));
      return true;
    });
  } else {
    // Every estimate in order, with the QuadrotorState it was computed from (same seq) where
    // that is still at hand; and, woken at least every control period, the newest state
    // without its estimate once the estimate has gone stale (NO_ESTIMATE and worse).
    const double give_up_s = c.config().timing.startup_timeout_s;
    std::deque<sdds::Received<msg::DisturbanceEstimate>> batch, pending;
    std::optional<sdds::Received<msg::DisturbanceEstimate>> last_estimate;
    const double estimate_max_age_s =
        sim::MaxAgeS(s.failsafe, s.failsafe.estimate_max_age_s, s.sim.control_dt_s);
    bool armed = false;
    auto ladder_fresh = [&](const sim::FlightModeLadder::Views& v) {
      const auto& f = s.failsafe;
      const double dt = s.sim.control_dt_s;
      return v.state.age_s <= sim::MaxAgeS(f, f.state_max_age_s, dt) &&
             v.vessel.age_s <= sim::MaxAgeS(f, f.vessel_max_age_s, dt) &&
             v.estimate.age_s <= sim::MaxAgeS(f, f.estimate_max_age_s, dt);
    };
    const auto tick = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(s.sim.control_dt_s));
    ok = c.RunWoken(
        [&] {
          const double now_s = static_cast<double>(sdds::SteadyNowNs()) * 1e-9;
          sim::FlightModeLadder::Views views{quad_in.View(), vessel_in.View(), estimate_in.View()};
          // A writer that has published its last step is done, not stale.
          for (sim::InputView* v : {&views.state, &views.vessel, &views.estimate}) {
            if (v->newest_seq >= c.steps()) v->age_s = 0.0;
          }
          // The ladder is armed once every input has been fresh at once: until then the loop
          // is still catching up with its start, which the startup timeout watches.
          if (!armed) {
            armed = ladder_fresh(views);
            if (!armed) views.state.age_s = views.vessel.age_s = views.estimate.age_s = 0.0;
          }
          estimate_in.TakeBacklog(batch);
          pending.insert(pending.end(), batch.begin(), batch.end());
          // An estimate can arrive before the state it was computed from (each reader has its
          // own delivery): it waits for that state.
          while (!pending.empty()) {
            const auto& e = pending.front();
            const auto seq = static_cast<std::int64_t>(e.sample.stamp().seq());
            if (seq <= last_seq) {
              pending.pop_front();
              continue;
            }
            auto q = quad_in.AtSeq(e.sample.stamp().seq());
            if (!q) q = quad_in.Latest();
            if (!q || static_cast<std::int64_t>(q->sample.stamp().seq()) < seq) break;
            last_estimate = e;
            command(*q, *vessel_in.Latest(), &e, now_s, views);
            pending.pop_front();
          }
          const auto q = quad_in.Latest();
          if (q && static_cast<std::int64_t>(q->sample.stamp().seq()) > last_seq &&
              (views.estimate.age_s > estimate_max_age_s ||
               controller.mode() != sim::FlightMode::kTracking)) {
            command(*q, *vessel_in.Latest(), last_estimate ? &*last_estimate : nullptr, now_s,
                    views);
          } else if (auto t = controller.Watch(now_s, views)) {
            // Nothing to answer (the plant is silent), but the ladder sees it go stale.
            ++transitions;
            spdlog::warn("{} -> {} with no new QuadrotorState since step {}: {}",
                         sim::ToString(t->from), sim::ToString(t->to), last_seq, t->cause);
          }
          if (last_seq >= c.steps()) return components::Component::Loop::kDone;
          if (views.state.age_s > give_up_s) {
            spdlog::error("no QuadrotorState for {:.1f} s (timing.startup_timeout_s): giving up",
                          views.state.age_s);
            return components::Component::Loop::kFailed;
          }
          return components::Component::Loop::kContinue;
        },
        tick);
  }
  c.SetFigure("mode_transitions", static_cast<double>(transitions));
  for (int m = 1; m < 4; ++m) {
    c.SetFigure(std::string("time_in_") + sim::ToString(static_cast<sim::FlightMode>(m)) + "_s",
                time_in_mode[m]);
  }
  if (not_finite > 0) c.SetFigure("commands_not_finite", static_cast<double>(not_finite));
  if (diverged_at >= 0) c.SetFigure("diverged_at_step", static_cast<double>(diverged_at));
  if (!ok) return 1;
  c.Finish();
  if (diverged_at >= 0) {
    spdlog::error("the loop diverged at step {}: {}", diverged_at, diverged_why);
    return 1;
  }
  spdlog::info("done");
  return 0;
}

}  // namespace shipland::components
