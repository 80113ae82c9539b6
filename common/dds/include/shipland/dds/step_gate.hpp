// The gate every per-step input passes (dds/validation.hpp): the field rules, the step rules
// and the writer lock, and where the writer runs a standby whose samples are used (the rule on
// times is dds/standby_rule.hpp).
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

#include "shipland/core/ring.hpp"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/endpoints_common.hpp"
#include "shipland/dds/field_checks.hpp"
#include "shipland/dds/standby_rule.hpp"

namespace shipland::dds {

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
    if (standby_.instances > 1) kept_ = Kept(std::max<std::size_t>(standby_.kept, 1));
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
    // that step for as long as it has waited (FailoverDue).
    FailoverTimes times{now_ns, -1, a.last_valid_ns};
    for (std::size_t i = 0; i < kept_.size(); ++i) {
      if (kept_[i].sample.stamp().instance() == to) {
        times.other_waiting_since_ns = kept_[i].receive_steady_ns;
        break;
      }
    }
    const std::optional<std::int64_t> silent = FailoverDue(standby_, times);
    if (!silent) return std::nullopt;
    const std::int64_t silent_ns = *silent;
    std::size_t first = out.size();
    for (std::size_t i = 0; i < kept_.size(); ++i) {
      const Received<Sample>& k = kept_[i];
      const auto seq = static_cast<std::int64_t>(k.sample.stamp().seq());
      if (k.sample.stamp().instance() == to && seq > delivered_seq_) out.push_back(k);
    }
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
    if (!w.has_lock || r.writer == w.locked) return;
    const std::optional<std::int64_t> silent =
        RejoinTakes(standby_, r.receive_steady_ns, w.last_valid_ns);
    if (!silent) return;
    const std::int64_t silent_ns = *silent;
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
    for (std::size_t i = 0; i < kept_.size(); ++i) {
      const Received<Sample>& k = kept_[i];
      const auto seq = static_cast<std::int64_t>(k.sample.stamp().seq());
      if (k.sample.stamp().instance() == to && seq > delivered_seq_) pending_.push_back(k);
    }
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
  using Kept = core::Ring<Received<Sample>>;
  Kept kept_;
  std::optional<Failover> changed_over_;   // ChangeOverNow, until the next TakeOver
  std::vector<Received<Sample>> pending_;  // its steps, and those after them
  std::int64_t last_log_ns_ = 0;
  std::uint64_t since_log_ = 0;
};

template <typename Sample>
std::unique_ptr<SampleGate<Sample>> MakeStepGate(const std::string& topic, const sim::Scenario& s,
                                                 const sim::StandbySettings& standby,
                                                 StepRule rule) {
  return std::make_unique<StepGate<Sample>>(topic, ValidationLimits::Of(s), rule, true,
                                            StandbyRule::Of(s, standby, topic));
}

}  // namespace shipland::dds
