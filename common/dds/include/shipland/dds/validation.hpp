// The checks every reader makes before a sample reaches anything (one mechanism for every
// transport: dds::Reader and the loopback call the gate): fields finite and inside the physical
// envelope of their type (scenario key failsafe.envelope), the stamp's time that of its step,
// seq strictly increasing and never further ahead than the time since the previous sample
// allows, and one writer per topic and instance: the reader locks onto the first writer it
// accepts and refuses every other until that one is gone (where the topic's writer runs a
// standby, StepGate also chooses whose samples are used). A refused sample is counted per reason
// (InputStatus.refused) and logged at most once a second per input with the reason and field.
#pragma once

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ShiplandTypes.h"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/endpoints_common.hpp"
#include "shipland/sim/scenario.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::dds {

// What the field rules need of a scenario.
struct ValidationLimits {
  sim::SampleEnvelope envelope;
  core::SaturationBounds bounds;
  double control_dt_s = 0.001;
  std::int64_t steps = 0;  // the horizon's last step
  static ValidationLimits Of(const sim::Scenario& s) {
    return ValidationLimits{s.failsafe.envelope, s.controller.bounds, s.sim.control_dt_s,
                            s.ControlSteps()};
  }
};

// A field's problem: its reason and "z2_m = nan" or "z2_m = 1e+308 (|z2_m| <= 30)".
struct FieldProblem {
  Refusal reason;
  std::string field;
};

namespace detail {

class FieldCheck {
 public:
  // |v| <= limit and finite.
  FieldCheck& Abs(const char* name, double v, double limit) {
    if (problem_) return *this;
    if (!std::isfinite(v)) {
      Fail(Refusal::kNotFinite, name, v, "");
    } else if (std::abs(v) > limit) {
      char lim[64];
      std::snprintf(lim, sizeof(lim), " (|%s| <= %g)", name, limit);
      Fail(Refusal::kOutOfEnvelope, name, v, lim);
    }
    return *this;
  }
  template <typename Array>
  FieldCheck& AbsAll(const char* name, const Array& a, double limit) {
    // The element's name is only spelled out for a refusal: a good sample allocates nothing.
    for (std::size_t i = 0; i < a.size() && !problem_; ++i) {
      if (std::isfinite(a[i]) && std::abs(a[i]) <= limit) continue;
      Abs((std::string(name) + "[" + std::to_string(i) + "]").c_str(), a[i], limit);
    }
    return *this;
  }
  // lo <= v <= hi and finite.
  FieldCheck& Within(const char* name, double v, double lo, double hi) {
    if (problem_) return *this;
    if (!std::isfinite(v)) {
      Fail(Refusal::kNotFinite, name, v, "");
    } else if (v < lo || v > hi) {
      char lim[96];
      std::snprintf(lim, sizeof(lim), " (%g <= %s <= %g)", lo, name, hi);
      Fail(Refusal::kOutOfEnvelope, name, v, lim);
    }
    return *this;
  }
  std::optional<FieldProblem> problem() const { return problem_; }

 private:
  void Fail(Refusal r, const std::string& name, double v, const char* limit) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), " = %g", v);
    problem_ = FieldProblem{r, name + buf + limit};
  }
  std::optional<FieldProblem> problem_;
};

inline void CheckStamp(FieldCheck& c, const msg::StepStamp& st, const ValidationLimits& l) {
  c.Within("stamp.sim_time_s", st.sim_time_s(), 0.0,
           static_cast<double>(l.steps + l.envelope.seq_lead_steps + 1) * l.control_dt_s);
}

}  // namespace detail

// The field rules of each sample type.
inline std::optional<FieldProblem> CheckFields(const msg::VesselState& m,
                                               const ValidationLimits& l) {
  const sim::SampleEnvelope& e = l.envelope;
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.Abs("x2_m", m.x2_m(), e.max_abs_position_m)
      .Abs("y2_m", m.y2_m(), e.max_abs_position_m)
      .Abs("z2_m", m.z2_m(), e.max_abs_heave_m)
      .Abs("psi2_rad", m.psi2_rad(), e.max_abs_heading_rad)
      .Abs("u2_mps", m.u2_mps(), e.max_abs_speed_mps)
      .Abs("v2_mps", m.v2_mps(), e.max_abs_speed_mps)
      .Abs("w2_mps", m.w2_mps(), e.max_abs_speed_mps)
      .Abs("r2_radps", m.r2_radps(), e.max_abs_rate_radps)
      .Abs("heave_acc_mps2", m.heave_acc_mps2(), e.max_abs_accel)
      .Abs("yaw_acc_radps2", m.yaw_acc_radps2(), e.max_abs_accel)
      .Abs("deck_roll_rad", m.deck_roll_rad(), e.max_abs_deck_tilt_rad)
      .Abs("deck_pitch_rad", m.deck_pitch_rad(), e.max_abs_deck_tilt_rad)
      .Abs("deck_roll_rate_radps", m.deck_roll_rate_radps(), e.max_abs_rate_radps)
      .Abs("deck_pitch_rate_radps", m.deck_pitch_rate_radps(), e.max_abs_rate_radps)
      .AbsAll("truth_d_tf_N", m.truth_d_tf_N(), 1e6)
      .Abs("truth_d_t4_Nm", m.truth_d_t4_Nm(), 1e6)
      .AbsAll("truth_sensor_error", m.truth_sensor_error(), 1e6);
  return c.problem();
}

inline std::optional<FieldProblem> CheckFields(const msg::VesselTruth& m,
                                               const ValidationLimits& l) {
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.AbsAll("d_tf_N", m.d_tf_N(), 1e6)
      .Abs("d_t4_Nm", m.d_t4_Nm(), 1e6)
      .AbsAll("sensor_error", m.sensor_error(), 1e6);
  return c.problem();
}

inline std::optional<FieldProblem> CheckFields(const msg::QuadrotorState& m,
                                               const ValidationLimits& l) {
  const sim::SampleEnvelope& e = l.envelope;
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.Abs("p_E_m[0]", m.p_E_m()[0], e.max_abs_position_m)
      .Abs("p_E_m[1]", m.p_E_m()[1], e.max_abs_position_m)
      .Abs("p_E_m[2]", m.p_E_m()[2], e.max_abs_altitude_m)
      .Abs("eta_rad[0]", m.eta_rad()[0], e.max_abs_tilt_rad)
      .Abs("eta_rad[1]", m.eta_rad()[1], e.max_abs_tilt_rad)
      .Abs("eta_rad[2]", m.eta_rad()[2], e.max_abs_heading_rad)
      .AbsAll("V_B_mps", m.V_B_mps(), e.max_abs_speed_mps)
      .AbsAll("Omega_B_radps", m.Omega_B_radps(), e.max_abs_rate_radps)
      .AbsAll("truth_d_f_N", m.truth_d_f_N(), 1e6)
      .AbsAll("truth_d_m_Nm", m.truth_d_m_Nm(), 1e6);
  if (!c.problem() && m.command_seq() != ~std::uint64_t{0} && m.command_seq() > m.stamp().seq()) {
    return FieldProblem{Refusal::kOutOfEnvelope,
                        "command_seq = " + std::to_string(m.command_seq()) +
                            " (a command of a later step than the state's " +
                            std::to_string(m.stamp().seq()) + ")"};
  }
  return c.problem();
}

inline std::optional<FieldProblem> CheckFields(const msg::QuadrotorTruth& m,
                                               const ValidationLimits& l) {
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.AbsAll("d_f_N", m.d_f_N(), 1e6).AbsAll("d_m_Nm", m.d_m_Nm(), 1e6);
  return c.problem();
}

inline std::optional<FieldProblem> CheckFields(const msg::DisturbanceEstimate& m,
                                               const ValidationLimits& l) {
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.AbsAll("Dhat", m.Dhat(), l.envelope.max_abs_estimate)
      .AbsAll("z", m.z(), l.envelope.max_abs_estimate);
  return c.problem();
}

inline std::optional<FieldProblem> CheckFields(const msg::ControlCommand& m,
                                               const ValidationLimits& l) {
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.AbsAll("U0", m.U0(), l.envelope.max_abs_U0);
  static const char* kU[4] = {"U[0]", "U[1]", "U[2]", "U[3]"};
  for (int i = 0; i < 4; ++i) {
    const double tol = 1e-9 * std::max(1.0, std::abs(l.bounds.upper[i]));
    c.Within(kU[i], m.U()[i], l.bounds.lower[i] - tol, l.bounds.upper[i] + tol);
  }
  c.Within("F_total_N", m.F_total_N(), 0.0, 1e6).AbsAll("M_B_Nm", m.M_B_Nm(), 1e6);
  return c.problem();
}

inline std::optional<FieldProblem> CheckFields(const msg::LandingStatus& m,
                                               const ValidationLimits& l) {
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.AbsAll("e1", m.e1(), 1e9)
      .AbsAll("e2", m.e2(), 1e9)
      .Within("flight_mode", m.flight_mode(), 0, 3)
      .Within("landing_phase", m.landing_phase(), 0, 5)
      .Within("forecast_horizon_s", m.forecast_horizon_s(), 0.0, 1e6)
      .Within("forecast_heave_m", m.forecast_heave_m(), -1e6, 1e6)
      .Within("forecast_heave_rate_mps", m.forecast_heave_rate_mps(), -1e6, 1e6)
      .Within("forecast_deck_roll_rad", m.forecast_deck_roll_rad(), -1e3, 1e3)
      .Within("forecast_deck_pitch_rad", m.forecast_deck_pitch_rad(), -1e3, 1e3);
  return c.problem();
}

// How far a sample's seq may run ahead. Every rule refuses a seq past the horizon, a repeated
// one and one that goes backwards.
enum class StepRule {
  kLockstep,  // each writer publishes every step in order: the next seq is the previous + 1
  // the writers are paced on real time and the reader exists before the run starts: step
  // seq's time may not be further ahead of the time since the reader was created than
  // failsafe.envelope.seq_lead_steps (a consumer that fell behind may jump to the newest)
  kRealtime,
  kAny,  // a reader that may join a run late (a recorder, a launch): no bound from time
};

// Where a topic's writer runs a standby (sim::StandbySettings): how many instances write it and
// when a reader changes over.
struct StandbyRule {
  int instances = 1;                      // 1: no standby
  std::int64_t failover_ns = 10'000'000;  // one deadline
  std::int64_t grace_ns = 2'000'000'000;  // the first instance never heard: the others' wait
  // How long an instance's writer is silent before a new writer may take it (a restarted
  // process rejoining): one failover time of the consumers, whatever this reader's own rule.
  std::int64_t rejoin_ns = 10'000'000;
  // The rule of topic's writer in scenario s (1 instance for a topic the topology lacks).
  static StandbyRule Of(const sim::Scenario& s, const std::string& topic) {
    StandbyRule r;
    for (const auto& t : sim::topology::Topics()) {
      if (t.name == topic && s.standby.Has(t.writer)) r.instances = 2;
    }
    r.failover_ns = static_cast<std::int64_t>(s.FailoverS() * 1e9);
    r.rejoin_ns = r.failover_ns;
    r.grace_ns = static_cast<std::int64_t>(s.standby.startup_grace_s * 1e9);
    r.kept = std::max<std::size_t>(
        kMinKept, static_cast<std::size_t>(2.0 * s.FailoverS() / s.sim.control_dt_s) + 1);
    return r;
  }
  // The recorder's: its reader is reliable and receives every sample of both instances, a
  // writer's repaired ones late under load (a 10 ms rule had it change over and back several
  // times a second in a loaded run while no consumer did): it changes over after 20 failover
  // times, at least 0.25 s, and keeps the steps of twice that at the control rate; in lockstep,
  // where steps go as fast as the processes can, kLockstepKept of them.
  static StandbyRule ForRecorder(const sim::Scenario& s, const std::string& topic, bool lockstep) {
    StandbyRule r = Of(s, topic);
    r.failover_ns = std::max<std::int64_t>(20 * r.failover_ns, 250'000'000);
    r.kept = std::max<std::size_t>(
        r.kept, static_cast<std::size_t>(2.0 * static_cast<double>(r.failover_ns) * 1e-9 /
                                         s.sim.control_dt_s) +
                    1);
    if (lockstep) r.kept = std::max(r.kept, kLockstepKept);
    return r;
  }
  // A distributed lockstep run here steps at 2-4 kHz (configs/paper.yaml's 12 s with two
  // standbys in about 6 s with the suite beside it): 534 steps came in the 0.25 s after a kill,
  // and with the 501 kept for realtime the recorder lost them. 8 192 serve up to 32 kHz.
  static constexpr std::size_t kLockstepKept = 8192;
  // How many of the other instance's steps a reader keeps for a failover: two failover times
  // of steps, and more than the vessel's lead (its writer runs furthest ahead).
  static constexpr std::size_t kMinKept = 4 * sim::topology::kVesselLead;
  std::size_t kept = kMinKept;
};

// The gate of one per-step input: CheckFields, the step rules and the writer lock, per
// instance of the topic's writer (the stamp's instance; one writer locked onto for each). Where
// the writer runs a standby, the reader delivers one instance's samples (the first's, from the
// start) and keeps the other's recent ones; once a step the other sent has waited the failover
// time without a valid sample of it from the instance in use, and that one has sent nothing
// valid for as long (killed, frozen, or sending only refused samples), it changes over to the other
// and delivers its kept samples of the steps after the last it delivered, then its new ones. It
// does not change back by itself: a former instance that recovers is the standby from then on
// (docs/standby.md).
// Realtime: when this process's run began on the steady clock, for the step rule's lead (a
// step far ahead of the time the reader has run is refused); 0: when each gate was made. A
// restarted process joins a run under way: the launch gives it the run's start (--run-start).
inline std::atomic<std::int64_t>& RunStartSteadyNs() {
  static std::atomic<std::int64_t> ns{0};
  return ns;
}

template <typename Sample>
class StepGate final : public SampleGate<Sample> {
 public:
  static constexpr int kMaxInstances = 2;

  // check_fields false: only the step rules and the writer lock (a recorder, which keeps what
  // the topic's writer sent whatever it holds, and marks what the consumers refuse).
  StepGate(std::string topic, const ValidationLimits& limits, StepRule rule,
           bool check_fields = true, StandbyRule standby = {})
      : topic_(std::move(topic)),
        limits_(limits),
        rule_(rule),
        check_fields_(check_fields),
        standby_(standby),
        created_ns_(RunStartSteadyNs().load() > 0 ? RunStartSteadyNs().load() : SteadyNowNs()) {
    standby_.instances = std::clamp(standby_.instances, 1, kMaxInstances);
    if (standby_.instances > 1) kept_.Allocate(std::max<std::size_t>(standby_.kept, 1));
  }

  std::optional<Refusal> Check(const Received<Sample>& r, std::string* field) override {
    std::optional<FieldProblem> p;
    if (check_fields_) p = CheckFields(r.sample, limits_);
    std::lock_guard<std::mutex> lock(mutex_);
    const int i = r.sample.stamp().instance();
    if (!p && i >= standby_.instances) {
      p = FieldProblem{Refusal::kForeignWriter,
                       "stamp.instance = " + std::to_string(i) +
                           (standby_.instances == 1
                                ? " (this topic's writer runs no standby: standby.components)"
                                : " (its writer runs instances 0 and 1)")};
    }
    if (!p) Rejoined(r, i);
    if (!p) p = CheckStep(r, writers_[static_cast<std::size_t>(std::min(i, kMaxInstances - 1))]);
    if (!p) {
      Writer& w = writers_[static_cast<std::size_t>(i)];
      w.locked = r.writer;
      w.has_lock = true;
      w.last_seq = static_cast<std::int64_t>(r.sample.stamp().seq());
      w.last_valid_ns = r.receive_steady_ns;
      if (w.first_ns < 0) w.first_ns = r.receive_steady_ns;
      return std::nullopt;
    }
    if (field != nullptr) *field = p->field;
    Log(r, *p);
    return p->reason;
  }

  void WriterGone(const WriterId& gone) override {
    std::lock_guard<std::mutex> lock(mutex_);
    for (int i = 0; i < standby_.instances; ++i) {
      Writer& w = writers_[static_cast<std::size_t>(i)];
      if (!w.has_lock || gone != w.locked) continue;
      spdlog::info("{}: the writer this reader locked onto{} is gone: another may take over",
                   topic_, standby_.instances > 1 ? " for instance " + std::to_string(i) : "");
      w.has_lock = false;
    }
  }

  bool Use(const Received<Sample>& r) override {
    if (standby_.instances == 1) return true;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto seq = static_cast<std::int64_t>(r.sample.stamp().seq());
    if (r.sample.stamp().instance() == active_ && changed_over_) {
      // Changed over at a rejoin: delivered after the kept steps, in order (TakeOver).
      if (seq > delivered_seq_) {
        pending_.push_back(r);
        delivered_seq_ = seq;
      }
      return false;
    }
    if (r.sample.stamp().instance() == active_) {
      delivered_seq_ = std::max(delivered_seq_, seq);
      while (!kept_.empty() &&
             kept_.front().sample.stamp().seq() <= static_cast<std::uint64_t>(delivered_seq_)) {
        kept_.pop_front();
      }
      return true;
    }
    if (seq > delivered_seq_) {
      kept_.push_back(r);  // the oldest goes when it is full
    }
    return false;
  }

  std::optional<Failover> TakeOver(std::int64_t now_ns,
                                   std::vector<Received<Sample>>& out) override {
    if (standby_.instances == 1) return std::nullopt;
    std::lock_guard<std::mutex> lock(mutex_);
    if (changed_over_) {
      out.insert(out.end(), pending_.begin(), pending_.end());
      pending_.clear();
      const Failover f = *changed_over_;
      changed_over_.reset();
      if (f.first_seq < 0) return std::nullopt;  // nothing kept of the other: no step used
      return f;
    }
    const Writer& a = writers_[static_cast<std::size_t>(active_)];
    const int to = 1 - active_;
    // The other's oldest kept step after the last delivered: the instance in use has not sent
    // that step for as long as it has waited. Per step, not since the last sample: a stall of
    // both (upstream, or the machine) is no reason to change over.
    const Received<Sample>* oldest = nullptr;
    kept_.ForEach([&](const Received<Sample>& k) {
      if (k.sample.stamp().instance() == to) oldest = &k;
      return oldest == nullptr;
    });
    if (oldest == nullptr) return std::nullopt;
    const std::int64_t waited_ns = now_ns - oldest->receive_steady_ns;
    if (waited_ns <= (a.last_valid_ns >= 0 ? standby_.failover_ns : standby_.grace_ns)) {
      return std::nullopt;
    }
    // And the instance in use has sent nothing valid for as long (a late joiner is served
    // each writer's history in a burst of its own: the other's may come first).
    if (a.last_valid_ns >= 0 && now_ns - a.last_valid_ns <= standby_.failover_ns) {
      return std::nullopt;
    }
    const std::int64_t silent_ns = a.last_valid_ns >= 0 ? now_ns - a.last_valid_ns : waited_ns;
    std::size_t first = out.size();
    kept_.ForEach([&](const Received<Sample>& k) {
      const auto seq = static_cast<std::int64_t>(k.sample.stamp().seq());
      if (k.sample.stamp().instance() == to && seq > delivered_seq_) out.push_back(k);
      return true;
    });
    if (out.size() == first) return std::nullopt;  // nothing newer than what was used
    Failover f;
    f.from = active_;
    f.to = to;
    f.last_seq = delivered_seq_;
    f.first_seq = static_cast<std::int64_t>(out[first].sample.stamp().seq());
    f.silent_s = static_cast<double>(silent_ns) * 1e-9;
    active_ = to;
    delivered_seq_ = static_cast<std::int64_t>(out.back().sample.stamp().seq());
    kept_.clear();
    spdlog::warn(
        "{}: instance {} sent nothing valid for {:.1f} ms: using instance {} from step {} (the "
        "last used of {} was {}; {} step(s) without a valid sample)",
        topic_, f.from, f.silent_s * 1e3, f.to, f.first_seq, f.from,
        f.last_seq < 0 ? std::string("none") : std::to_string(f.last_seq),
        f.first_seq - f.last_seq - 1);
    return f;
  }

 private:
  // What the gate knows of one instance's writer.
  struct Writer {
    bool has_lock = false;
    WriterId locked{};
    std::int64_t last_seq = -1;
    std::int64_t last_valid_ns = -1;  // steady time of its latest accepted sample
    std::int64_t first_ns = -1;       // of its first
  };

  // A run with a standby: a new writer may take an instance whose locked writer has sent
  // nothing valid for longer than the failover time (its process died, and the launch started
  // it again: it rejoins, docs/standby.md). It is then checked as a writer's first sample. A
  // live instance's lock is never taken.
  void Rejoined(const Received<Sample>& r, int i) {
    Writer& w = writers_[static_cast<std::size_t>(i)];
    if (standby_.instances < 2 || !w.has_lock || r.writer == w.locked || w.last_valid_ns < 0) {
      return;
    }
    const std::int64_t silent_ns = r.receive_steady_ns - w.last_valid_ns;
    if (silent_ns <= standby_.rejoin_ns) return;
    spdlog::warn(
        "{}: instance {}'s writer has sent nothing valid for {:.0f} ms: a new writer {} takes "
        "instance {} (a restarted process rejoining) as the standby",
        topic_, i, static_cast<double>(silent_ns) * 1e-6, WriterText(r.writer), i);
    w.has_lock = false;
    w.last_seq = -1;
    // The instance in use (a reader on a longer rule, the recorder, had not changed over yet):
    // the other's kept steps now, so that the rejoined one is the standby.
    if (i == active_) ChangeOverNow(silent_ns);
  }

  // The change-over of TakeOver without its wait: the kept steps of the other after the last
  // delivered go out at the next TakeOver, before any later one.
  void ChangeOverNow(std::int64_t silent_ns) {
    const int to = 1 - active_;
    Failover f;
    f.from = active_;
    f.to = to;
    f.last_seq = delivered_seq_;
    f.first_seq = -1;
    f.silent_s = static_cast<double>(silent_ns) * 1e-9;
    pending_.clear();
    kept_.ForEach([&](const Received<Sample>& k) {
      const auto seq = static_cast<std::int64_t>(k.sample.stamp().seq());
      if (k.sample.stamp().instance() == to && seq > delivered_seq_) pending_.push_back(k);
      return true;
    });
    if (!pending_.empty()) {
      f.first_seq = static_cast<std::int64_t>(pending_.front().sample.stamp().seq());
      delivered_seq_ = static_cast<std::int64_t>(pending_.back().sample.stamp().seq());
    }
    active_ = to;
    kept_.clear();
    changed_over_ = f;
    spdlog::warn("{}: using instance {} from step {} (instance {} was taken by a new writer)",
                 topic_, to, f.first_seq, f.from);
  }

  std::optional<FieldProblem> CheckStep(const Received<Sample>& r, const Writer& w) {
    const std::int64_t seq = static_cast<std::int64_t>(
        std::min<std::uint64_t>(r.sample.stamp().seq(), std::uint64_t{1} << 62));
    if (w.has_lock && r.writer != w.locked) {
      return FieldProblem{Refusal::kForeignWriter, "writer " + WriterText(r.writer) + " on host " +
                                                       std::to_string(r.writer_host) +
                                                       " (locked onto " + WriterText(w.locked) +
                                                       ")"};
    }
    const double t = r.sample.stamp().sim_time_s();
    const double expected = static_cast<double>(seq) * limits_.control_dt_s;
    if (std::abs(t - expected) > 1e-9 * std::max(1.0, expected)) {
      char buf[128];
      std::snprintf(buf, sizeof(buf), "stamp.sim_time_s = %.9g (step %lld is at %.9g s)", t,
                    static_cast<long long>(seq), expected);
      return FieldProblem{Refusal::kTimeMismatch, buf};
    }
    if (seq > limits_.steps) {
      return FieldProblem{Refusal::kSeqJump, "seq = " + std::to_string(seq) +
                                                 " (the horizon ends at step " +
                                                 std::to_string(limits_.steps) + ")"};
    }
    if (rule_ == StepRule::kRealtime) {
      const double run_s = static_cast<double>(r.receive_steady_ns - created_ns_) * 1e-9;
      const double ahead_s =
          expected - run_s -
          static_cast<double>(limits_.envelope.seq_lead_steps) * limits_.control_dt_s;
      if (ahead_s > 0.0) {
        char buf[160];
        std::snprintf(buf, sizeof(buf),
                      "seq = %lld is at %.3f s, %.3f s ahead of the %.3f s this reader has run",
                      static_cast<long long>(seq), expected, ahead_s, run_s);
        return FieldProblem{Refusal::kSeqJump, buf};
      }
    }
    if (w.last_seq < 0 || !w.has_lock) return std::nullopt;  // the first of a writer
    if (seq == w.last_seq)
      return FieldProblem{Refusal::kSeqRepeated, "seq = " + std::to_string(seq)};
    if (seq < w.last_seq) {
      return FieldProblem{Refusal::kSeqBackwards,
                          "seq = " + std::to_string(seq) + " after " + std::to_string(w.last_seq)};
    }
    if (rule_ == StepRule::kLockstep && seq != w.last_seq + 1) {
      return FieldProblem{Refusal::kSeqJump, "seq = " + std::to_string(seq) + " after " +
                                                 std::to_string(w.last_seq) +
                                                 " (lockstep: every step in order)"};
    }
    return std::nullopt;
  }

  // At most one line a second per input, with how many were refused since the last.
  void Log(const Received<Sample>& r, const FieldProblem& p) {
    ++since_log_;
    if (r.receive_steady_ns - last_log_ns_ < 1'000'000'000 && last_log_ns_ != 0) return;
    spdlog::warn("{}: refused {} sample(s) since the last report; latest seq {}: {}: {}", topic_,
                 since_log_, r.sample.stamp().seq(), ToString(p.reason), p.field);
    since_log_ = 0;
    last_log_ns_ = r.receive_steady_ns;
  }

  std::string topic_;
  ValidationLimits limits_;
  StepRule rule_;
  bool check_fields_;
  StandbyRule standby_;
  std::int64_t created_ns_;
  std::mutex mutex_;
  std::array<Writer, kMaxInstances> writers_{};
  int active_ = 0;                   // the instance whose samples are delivered
  std::int64_t delivered_seq_ = -1;  // the latest step delivered
  // The others' samples after it, in arrival order: a ring allocated once (a per-step sample
  // holds fixed-size arrays only, so keeping one allocates nothing on the delivering thread).
  class Kept {
   public:
    bool empty() const { return size_ == 0; }
    const Received<Sample>& front() const { return slots_[head_]; }
    void pop_front() {
      head_ = (head_ + 1) % slots_.size();
      --size_;
    }
    void Allocate(std::size_t n) { slots_.resize(n); }
    void push_back(const Received<Sample>& r) {
      if (size_ == slots_.size()) pop_front();
      slots_[(head_ + size_) % slots_.size()] = r;
      ++size_;
    }
    void clear() { head_ = size_ = 0; }
    template <typename F>
    void ForEach(F&& f) const {
      for (std::size_t i = 0; i < size_; ++i) {
        if (!f(slots_[(head_ + i) % slots_.size()])) return;
      }
    }

   private:
    std::vector<Received<Sample>> slots_;
    std::size_t head_ = 0, size_ = 0;
  };
  Kept kept_;
  std::optional<Failover> changed_over_;   // ChangeOverNow, until the next TakeOver
  std::vector<Received<Sample>> pending_;  // its steps, and those after them
  std::int64_t last_log_ns_ = 0;
  std::uint64_t since_log_ = 0;
};

template <typename Sample>
std::unique_ptr<SampleGate<Sample>> MakeStepGate(const std::string& topic, const sim::Scenario& s,
                                                 StepRule rule) {
  return std::make_unique<StepGate<Sample>>(topic, ValidationLimits::Of(s), rule, true,
                                            StandbyRule::Of(s, topic));
}

}  // namespace shipland::dds
