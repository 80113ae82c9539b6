// landing_controller (air side): the controller role bound to DDS. From QuadrotorState,
// VesselState and DisturbanceEstimate it publishes ControlCommand (U0, U, which inputs
// saturated, F_total and M) and LandingStatus. Every decision (the ladder, when to answer
// without an estimate, what is not sent) is the role's (sim/roles.hpp).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>
#include <optional>

#include "shipland/components/bindings.hpp"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/sim/roles.hpp"

namespace core = shipland::core;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;
namespace topics = shipland::dds::topics;

namespace shipland::components {

namespace {

using QuadIn = Input<msg::QuadrotorStatePubSubType>;
using VesselIn = Input<msg::VesselStatePubSubType>;
using EstimateIn = Input<msg::DisturbanceEstimatePubSubType>;

double NowS() {
  return static_cast<double>(sdds::SteadyNowNs()) * 1e-9;
}

void LogTransition(const sim::ModeTransition& t, const sim::QuadrotorSample* q, double loop_s) {
  if (t.diverged && q != nullptr) {
    spdlog::error("the loop diverged at step {} (t = {:.3f} s): {}; flying ABORT", q->k, q->t_s,
                  t.cause.c_str());
  }
  const auto level = t.to > t.from ? spdlog::level::warn : spdlog::level::info;
  if (q != nullptr) {
    spdlog::log(level, "{} -> {} at step {} (t = {:.3f} s, {:.3f} s into the loop): {}",
                sim::ToString(t.from), sim::ToString(t.to), q->k, q->t_s, loop_s, t.cause.c_str());
  } else {
    spdlog::log(level, "{} -> {} with no new QuadrotorState: {}", sim::ToString(t.from),
                sim::ToString(t.to), t.cause.c_str());
  }
}

// A change of the landing's phase: logged, and in the status the monitor reads.
void LogPhase(Component& c, const sim::ControllerRole& role) {
  const auto& t = role.last_phase_transition();
  if (!t) return;
  spdlog::info("landing {} -> {} at t = {:.3f} s: {}", sim::ToString(t->from), sim::ToString(t->to),
               t->t_s, t->cause.c_str());
  c.SetFigure("landing_phase", static_cast<double>(t->to));
  c.SetFigure("wave_offs", static_cast<double>(role.stats().wave_offs));
}

// The binding: the role, its inputs and outputs, and one step of the controller for a state.
struct Controller {
  Component& c;
  sim::ControllerRole role;
  QuadIn& quad_in;
  VesselIn& vessel_in;
  EstimateIn& estimate_in;
  sdds::SampleWriter<msg::ControlCommand>& command_out;
  sdds::SampleWriter<msg::LandingStatus>& status_out;
  std::int64_t last_vessel_seq = -1, answered = -1;
  double t0_s = NowS();

  // One command for state q, with the newest valid vessel state and the estimate e (of the
  // step before q's where it came, else the newest; none where none came), the ladder seeing
  // views measured at now_s. A command that is not finite is not sent (the role counts it).
  void Answer(const QuadIn::Received& q, const VesselIn::Received& v, const EstimateIn::Received* e,
              double now_s, const sim::FlightModeLadder::Views& views) {
    quad_in.MarkUsed(q);
    vessel_in.MarkUsed(v);
    if (e != nullptr) estimate_in.MarkUsed(*e);
    const sim::QuadrotorSample qs = sdds::QuadrotorSampleFromMsg(q.sample);
    const core::VesselKinematics vk = sdds::VesselKinematicsFromMsg(v.sample);
    const sim::VesselSample vs = sdds::VesselSampleFromMsg(v.sample);
    std::optional<sim::EstimateSample> es;
    if (e != nullptr) es = sdds::EstimateSampleFromMsg(e->sample);
    const auto vseq = static_cast<std::int64_t>(v.sample.stamp().seq());
    sim::ControllerRole::Inputs in{
        now_s, views, &qs, &vk, vseq != last_vessel_seq, es ? &*es : nullptr, &vs.state, &vs.deck};
    last_vessel_seq = vseq;
    std::optional<sim::ModeTransition> t;
    const sim::CommandSample out = role.Step(in, &t);
    if (t) LogTransition(*t, &qs, now_s - t0_s);
    LogPhase(c, role);
    answered = qs.k;
    c.Answered(qs.k);
    Send(out, q.sample, v.sample.stamp().seq());
  }

  // ControlCommand and LandingStatus of out (the status where the role says it is due),
  // answering state q with the vessel state of that seq; a command that is not finite is not
  // sent (the role counts it).
  void Send(const sim::CommandSample& out, const msg::QuadrotorState& q, std::uint64_t vessel_seq) {
    if (!out.finite()) {
      if (role.stats().commands_not_finite == 1) {
        spdlog::error("step {}: the law gave a non-finite command: not sent", out.k);
      }
      return;
    }
    msg::ControlCommand m = sdds::CommandMsgOf(out);
    m.state_publish_steady_ns(q.stamp().publish_steady_ns());
    command_out.Publish(m);
    if (!role.StatusDue(out)) return;  // timing.status_rate_hz
    msg::LandingStatus st = sdds::StatusMsgOf(out);
    st.stamp(m.stamp());
    st.vessel_seq(vessel_seq);
    status_out.Publish(st);
  }

  // Realtime: the newest state, once, as soon as it arrives, with the estimate of the step
  // before it (the observer's prediction, completed by the role) or else the newest one; the
  // older states of a batch are passed over (the plant holds only the newest command). With no
  // new state, the ladder alone.
  bool Realtime() {
    auto states = QuadIn::BacklogRing();
    constexpr double kNever = std::numeric_limits<double>::infinity();  // it answers itself
    const auto tick = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(c.scenario().sim.control_dt_s));
    return c.RunWoken(
        [&] {
          const double now_s = NowS();
          answered = std::max(answered, c.first_step() - 1);  // a rejoin: its state's step
          const auto views = role.Judge({quad_in.View(), vessel_in.View(), estimate_in.View()});
          quad_in.TakeBacklog(states);
          if (!states.empty() && sdds::SeqOf(states.back().sample) > answered) {
            const auto& q = states.back();
            auto e = estimate_in.AtSeq(q.sample.stamp().seq() - 1);
            if (!e) e = estimate_in.Latest();
            Answer(q, *vessel_in.Latest(), e ? &*e : nullptr, now_s, views);
          } else if (auto t = role.Watch(now_s, views)) {
            LogTransition(*t, nullptr, now_s - t0_s);
          }
          return c.AnswersEnd(views.state, quad_in.topic(), kNever);
        },
        tick);
  }

  // Lockstep: the role's step on the states and the estimate of step n; nothing is stale.
  bool Lockstep() {
    return c.RunLockstep(role, [&](std::int64_t n, const sim::StepSamples& out) {
      const auto received = quad_in.AtSeq(static_cast<std::uint64_t>(n));
      const msg::QuadrotorState& state = received->sample;
      if (const auto& t = role.last_transition()) {
        const auto q = sdds::QuadrotorSampleFromMsg(state);
        LogTransition(*t, &q, NowS() - t0_s);
      }
      LogPhase(c, role);
      c.Answered(n);
      Send(*out.command, state, static_cast<std::uint64_t>(n));
      return true;
    });
  }
};

}  // namespace

int BindLandingController(Component& c) {
  Controller b{c,
               sim::ControllerRole(c.scenario()),
               c.In<msg::QuadrotorStatePubSubType>(topics::kQuadrotorState),
               c.In<msg::VesselStatePubSubType>(topics::kVesselState),
               c.In<msg::DisturbanceEstimatePubSubType>(topics::kDisturbanceEstimate),
               c.Out<msg::ControlCommandPubSubType>(topics::kControlCommand),
               c.Out<msg::LandingStatusPubSubType>(topics::kLandingStatus)};
  c.TransfersStateOf(b.role);
  if (!c.Start()) return 1;
  spdlog::info("{} mode, {} steps", c.mode(), c.steps());
  if (c.scenario().landing.on) c.SetFigure("landing_phase", 1.0);  // HOLD, for the monitor
  const bool ok = c.lockstep() ? b.Lockstep() : b.Realtime();
  for (const auto& [name, value] : b.role.Figures()) c.SetFigure(name, value);
  const auto& st = b.role.stats();
  return c.End(ok, st.diverged_at_step < 0 ? std::string()
                                           : fmt::format("the loop diverged at step {}: {}",
                                                         st.diverged_at_step, st.diverged_why));
}

}  // namespace shipland::components
