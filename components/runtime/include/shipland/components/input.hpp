// One input of a component: the reader on the component's transport and what its listener
// fills (newest sample, backlog of a trigger, history by step), owned together so that the
// reader goes first. See component.hpp.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "shipland/core/ring.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/latency_histogram.hpp"
#include "shipland/dds/ports.hpp"
#include "shipland/sim/failsafe.hpp"
#include "shipland/sim/live.hpp"
#include "shipland/sim/role.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::components {

// What the status thread reads of an input, whatever its sample type.
class InputBase {
 public:
  virtual ~InputBase() = default;
  virtual const std::string& topic() const = 0;
  virtual const dds::ReaderCounters& counters() const = 0;
  virtual std::int64_t LatestSeq() const = 0;  // -1 before the first sample
  // The first step of the newest unbroken run of steps received (every one since); -1: none.
  virtual std::int64_t ContiguousFrom() const = 0;
  virtual std::int64_t LastReceiveSteadyNs() const = 0;
  virtual std::size_t Poll() = 0;
  virtual dds::LatencyHistogram& receive_latency() = 0;
  virtual dds::LatencyHistogram& use_age() = 0;
  // The input's freshness now, for the failsafe ladder.
  virtual sim::InputView View() const = 0;
  virtual bool HasBacklog() const = 0;
  // Lockstep: puts the sample that step n reads (of step n - lag; none while that is before
  // step 0) into its slot of in, and marks it used. False, with why, when the newest sample is
  // of another step: the lockstep is broken.
  virtual bool GatherForStep(std::int64_t n, sim::StepSamples& in, std::string* why) = 0;

  // Realtime, what a live step is given (sim/live.hpp): the newest sample, the one of step seq,
  // or the trigger's oldest pending sample, into its slot of in, with its freshness; false
  // where there is none (the view is filled all the same).
  virtual bool GiveNewest(sim::StepSamples& in, sim::LiveInput& live) = 0;
  virtual bool GiveAt(std::int64_t seq, sim::StepSamples& in, sim::LiveInput& live) = 0;
  virtual bool GivePending(sim::StepSamples& in, sim::LiveInput& live) = 0;
  // The sample given last is marked used, the first time only (its age at use; a command's
  // state-to-command latency, InputSpec::round_trip).
  virtual void MarkGiven() = 0;
  // The sample of step seq among the recent ones into in (not given: a lookup); false where
  // it is not held.
  virtual bool PutAt(std::int64_t seq, sim::StepSamples& in) const = 0;
  virtual bool Holds(std::int64_t seq) const = 0;
  // The seq and the publish time (steady clock) of the sample given last; -1 and 0 before any.
  virtual std::int64_t GivenSeq() const = 0;
  virtual std::int64_t GivenPublishSteadyNs() const = 0;
  // A trigger's samples not yet stepped: the backlog is appended in order (with newest_only,
  // all but the newest are passed over); the oldest is the front.
  virtual void TakePending(bool newest_only) = 0;
  virtual std::size_t Pending() const = 0;
  virtual std::int64_t PendingSeq() const = 0;
  virtual void PopPending() = 0;
  // InputSpec::round_trip: the latency from the answered state's publish to each sample's
  // receipt, over the samples used.
  dds::LatencyHistogram& round_trip() { return round_trip_; }

  const sim::topology::InputSpec& spec() const { return spec_; }
  sim::StepSlot slot() const { return slot_; }
  bool heard() const { return counters().received.load() > 0; }

 protected:
  explicit InputBase(const sim::topology::InputSpec& spec)
      : spec_(spec), slot_(sim::SlotOf(spec.topic)) {}
  dds::LatencyHistogram round_trip_;

 private:
  sim::topology::InputSpec spec_;
  sim::StepSlot slot_;
};

// One input of a role: the newest sample, and as the topology declares, in realtime every
// sample of a trigger in order (a backlog) and the recent samples by step (a history).
template <typename PubSubType>
class Input final : public InputBase {
 public:
  using Sample = typename PubSubType::type;
  using Received = dds::Received<Sample>;
  static constexpr std::size_t kBacklogCapacity = 1000;
  // Lockstep: the samples every input keeps by step number, so that a step finds its sample
  // when the writer has run ahead (the vessel by sim::topology::kVesselLead; a state of the
  // next step before the observer took this one's).
  static constexpr std::size_t kLockstepHistory = 2 * sim::topology::kVesselLead + 16;
  // A standby's (launch --standby): the loop does not wait for it, so it may start, or fall,
  // behind by more than that (seen: 119 steps at its start) and catches up on what it holds.
  static constexpr std::size_t kStandbyLockstepHistory = 16384;

  using MakeReader = std::function<std::unique_ptr<dds::SampleReader<Sample>>(
      typename dds::SampleReader<Sample>::Tap)>;
  // make creates the reader on the component's transport, with the tap it is given; standby:
  // this process is its component's standby.
  Input(const sim::topology::InputSpec& spec, bool realtime, const MakeReader& make,
        bool standby = false)
      : InputBase(spec),
        keep_backlog_(realtime && spec.trigger()),
        backlog_(keep_backlog_ ? kBacklogCapacity : 1),
        history_(realtime  ? static_cast<std::size_t>(spec.history)
                 : standby ? kStandbyLockstepHistory
                           : kLockstepHistory),
        batch_(keep_backlog_ ? kBacklogCapacity : 1),
        pending_(keep_backlog_ ? 2 * kBacklogCapacity : 1) {
    reader_ = make([this](const Received& r) { Keep(r); });
  }
  ~Input() override { reader_.reset(); }  // no listener runs past this line

  std::optional<Received> Latest() const { return reader_->mailbox().Latest(); }
  std::int64_t ContiguousFrom() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return contiguous_from_;
  }
  std::int64_t LatestSeq() const override {
    const auto latest = Latest();
    return latest ? static_cast<std::int64_t>(latest->sample.stamp().seq()) : -1;
  }
  // The sample of step seq among the recent ones (realtime, with a history), if still held.
  std::optional<Received> AtSeq(std::uint64_t seq) const {
    if (history_.empty()) return std::nullopt;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto& slot = history_[seq % history_.size()];
    if (!slot || slot->sample.stamp().seq() != seq) return std::nullopt;
    return slot;
  }
  bool HasBacklog() const override { return !BacklogEmpty(); }
  bool BacklogEmpty() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return backlog_.empty();
  }
  // Moves every queued trigger sample into out (cleared first), oldest first: the two rings
  // exchange their storage (a ring of another capacity is given the backlog's first, once).
  void TakeBacklog(core::Ring<Received>& out) {
    if (out.capacity() != kBacklogCapacity) out = BacklogRing();
    out.clear();
    std::lock_guard<std::mutex> lock(mutex_);
    out.swap(backlog_);
  }
  // A ring to take the backlog into.
  static core::Ring<Received> BacklogRing() { return core::Ring<Received>(kBacklogCapacity); }
  void MarkUsed(const Received& r) { reader_->MarkUsed(r); }
  bool GatherForStep(std::int64_t n, sim::StepSamples& in, std::string* why) override {
    const std::int64_t want = n - spec().lag;
    if (want < 0) return true;  // none yet
    if (spec().lag > 1) {       // a clock only: used as one, not read
      if (const auto r = AtSeq(static_cast<std::uint64_t>(want))) MarkUsed(*r);
      return true;
    }
    const auto r = AtSeq(static_cast<std::uint64_t>(want));
    given_ = r;
    if (!r) {
      const std::int64_t got = LatestSeq();
      *why = "lockstep broken: step " + std::to_string(n) + " expected " + topic() + " " +
             std::to_string(want) + ", newest " + (got >= 0 ? std::to_string(got) : "none") +
             " (a step missing, or more than " + std::to_string(history_.size()) + " ahead)";
      return false;
    }
    Use(*r);
    dds::PutInto(r->sample, in);
    return true;
  }

  bool GiveNewest(sim::StepSamples& in, sim::LiveInput& live) override {
    return Give(Latest(), in, live);
  }
  bool GiveAt(std::int64_t seq, sim::StepSamples& in, sim::LiveInput& live) override {
    return Give(seq >= 0 ? AtSeq(static_cast<std::uint64_t>(seq)) : std::nullopt, in, live);
  }
  bool GivePending(sim::StepSamples& in, sim::LiveInput& live) override {
    return Give(pending_.empty() ? std::nullopt : std::optional<Received>(pending_.front()), in,
                live);
  }
  void MarkGiven() override {
    if (!given_ || !given_new_) return;
    given_new_ = false;
    Use(*given_);
  }
  bool PutAt(std::int64_t seq, sim::StepSamples& in) const override {
    const auto r = seq >= 0 ? AtSeq(static_cast<std::uint64_t>(seq)) : std::nullopt;
    if (!r) return false;
    dds::PutInto(r->sample, in);
    return true;
  }
  bool Holds(std::int64_t seq) const override {
    return seq >= 0 && AtSeq(static_cast<std::uint64_t>(seq)).has_value();
  }
  std::int64_t GivenSeq() const override {
    return given_ ? static_cast<std::int64_t>(given_->sample.stamp().seq()) : -1;
  }
  std::int64_t GivenPublishSteadyNs() const override {
    return given_ ? given_->sample.stamp().publish_steady_ns() : 0;
  }
  void TakePending(bool newest_only) override {
    TakeBacklog(batch_);
    for (std::size_t i = 0; i < batch_.size(); ++i) {
      pending_.push_back(batch_[i]);  // two backlogs behind: the oldest is passed over
    }
    while (newest_only && pending_.size() > 1) pending_.pop_front();
  }
  std::size_t Pending() const override { return pending_.size(); }
  std::int64_t PendingSeq() const override {
    return pending_.empty() ? -1 : static_cast<std::int64_t>(pending_.front().sample.stamp().seq());
  }
  void PopPending() override {
    if (!pending_.empty()) pending_.pop_front();
  }
  sim::InputView View() const override {
    sim::InputView v;
    v.refused = reader_->counters().RefusedTotal();
    const auto latest = Latest();
    if (!latest) return v;
    v.heard = true;
    v.age_s = static_cast<double>(reader_->AgeNs(*latest)) * 1e-9;
    v.newest_seq = static_cast<std::int64_t>(latest->sample.stamp().seq());
    return v;
  }

  const std::string& topic() const override { return reader_->topic(); }
  const dds::ReaderCounters& counters() const override { return reader_->counters(); }
  std::int64_t LastReceiveSteadyNs() const override {
    const auto latest = Latest();
    return latest ? latest->receive_steady_ns : 0;
  }
  std::size_t Poll() override { return reader_->Poll(); }
  dds::LatencyHistogram& receive_latency() override { return reader_->receive_latency(); }
  dds::LatencyHistogram& use_age() override { return reader_->use_age(); }

 private:
  // A sample given to a live step: into its slot, with its freshness; new where it is not the
  // one given last.
  bool Give(const std::optional<Received>& r, sim::StepSamples& in, sim::LiveInput& live) {
    live.view = View();
    if (!r) {
      live.is_new = false;
      return false;
    }
    live.is_new = !given_ || given_->sample.stamp().seq() != r->sample.stamp().seq();
    live.received_s = static_cast<double>(r->receive_steady_ns) * 1e-9;
    if (live.is_new) {
      given_ = r;
      given_new_ = true;
    }
    dds::PutInto(r->sample, in);
    return true;
  }
  void Use(const Received& r) {
    MarkUsed(r);
    if constexpr (std::is_same_v<Sample, msg::ControlCommand>) {
      if (spec().round_trip) {
        round_trip_.Record(r.receive_steady_ns - r.sample.state_publish_steady_ns(), false);
      }
    }
  }

  // On the middleware thread: hand off only.
  void Keep(const Received& r) {
    if (!keep_backlog_ && history_.empty()) return;
    std::lock_guard<std::mutex> lock(mutex_);
    // A loop kBacklogCapacity steps behind: the ring refuses the newest (the loop is stalled).
    if (keep_backlog_) backlog_.push_back(r);
    if (!history_.empty()) history_[r.sample.stamp().seq() % history_.size()] = r;
    const auto seq = static_cast<std::int64_t>(r.sample.stamp().seq());
    if (last_kept_ < 0 || seq > last_kept_ + 1) contiguous_from_ = seq;  // a run begins
    last_kept_ = std::max(last_kept_, seq);
  }

  const bool keep_backlog_;
  mutable std::mutex mutex_;
  core::Ring<Received> backlog_;  // a trigger's, realtime (kBacklogCapacity)
  // The recent samples by step number: a ring, slot seq % size (a slot holds the newest sample
  // of its residue; AtSeq checks the seq).
  std::vector<std::optional<Received>> history_;
  std::int64_t contiguous_from_ = -1, last_kept_ = -1;
  // Realtime, a trigger's: the backlog taken, and the samples not yet stepped (the loop's thread).
  core::Ring<Received> batch_, pending_;
  std::optional<Received> given_;  // the sample given last (the loop's thread)
  bool given_new_ = false;         // and not yet marked used
  // Last, so that it is created after and deleted before what its listener fills.
  std::unique_ptr<dds::SampleReader<Sample>> reader_;
};

}  // namespace shipland::components
