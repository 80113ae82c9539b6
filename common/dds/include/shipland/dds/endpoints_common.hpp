// What every transport of samples shares (endpoints.hpp for Fast DDS, loopback.hpp in one
// process): counters, the received sample with its times, the latest-value mailbox and the
// signal that wakes a component's loop.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "shipland/dds/clock.hpp"
#include "shipland/dds/latency_histogram.hpp"

namespace shipland::dds {

struct WriterCounters {
  std::atomic<std::uint64_t> published{0};
  std::atomic<std::uint32_t> offered_deadline_missed{0};
  std::atomic<std::int32_t> matched{0};
  std::atomic<std::int64_t> last_seq{-1};  // seq of the latest written (per-step types)
  // Counts one written sample (seq: its stamp's, or -1 for a type without one).
  void Wrote(std::int64_t seq) {
    published.fetch_add(1, std::memory_order_relaxed);
    if (seq >= 0) last_seq.store(seq, std::memory_order_relaxed);
  }
};

// Why a reader refused a sample (dds/validation.hpp); the order is InputStatus.refused's.
enum class Refusal : int {
  kNotFinite = 0,  // a field is NaN or infinite
  kOutOfEnvelope,  // a field outside the physical envelope of its type
  kSeqRepeated,    // the seq of the previous sample again
  kSeqBackwards,   // a seq before the previous sample's
  kSeqJump,        // further ahead than the time since the previous sample allows
  kTimeMismatch,   // sim_time_s is not the time of step seq
  kForeignWriter,  // not the writer the reader locked onto
};
inline constexpr int kRefusalReasons = 7;
inline const char* ToString(Refusal r) {
  static const char* names[kRefusalReasons] = {"not_finite",    "out_of_envelope", "seq_repeated",
                                               "seq_backwards", "seq_jump",        "time_mismatch",
                                               "foreign_writer"};
  return names[static_cast<int>(r)];
}

// A writer as the reader sees it: its GUID (16 bytes; the loopback numbers its writers).
using WriterId = std::array<std::uint8_t, 16>;
// Its GUID in hex, "|" between the participant's prefix and the entity.
inline std::string WriterText(const WriterId& w) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < w.size(); ++i) {
    out += digits[w[i] >> 4];
    out += digits[w[i] & 0xf];
    if (i == 11) out += '|';
  }
  return out;
}

// A reader's change from one instance of a topic's writer to another (a standby, launch
// --standby): the last step it used of the one, the first of the other, and how long the one
// had been silent.
struct Failover {
  int from = 0, to = 0;
  std::int64_t last_seq = -1;  // -1: none used of `from`
  std::int64_t first_seq = 0;
  double silent_s = 0.0;
};

struct ReaderCounters {
  std::array<std::atomic<std::uint32_t>, kRefusalReasons> refused{};
  // Counts a refusal and keeps its text ("seq_jump: seq = ... ").
  void Refused(Refusal why, const std::string& field) {
    refused[static_cast<int>(why)].fetch_add(1, std::memory_order_relaxed);
    std::lock_guard<std::mutex> lock(refusal_mutex_);
    last_refusal_ = std::string(ToString(why)) + ": " + field;
  }
  std::uint64_t RefusedTotal() const {
    std::uint64_t n = 0;
    for (const auto& r : refused) n += r.load(std::memory_order_relaxed);
    return n;
  }
  std::string LastRefusal() const {
    std::lock_guard<std::mutex> lock(refusal_mutex_);
    return last_refusal_;
  }
  std::atomic<std::uint64_t> received{0};
  std::atomic<std::uint32_t> requested_deadline_missed{0};
  std::atomic<std::uint32_t> samples_lost{0};
  std::atomic<std::uint32_t> liveliness_changes{0};
  std::atomic<std::int32_t> matched{0};
  // Where the topic's writer has a standby: the instance whose samples this reader delivers
  // (-1 before the first), its failovers and the first step of the latest one.
  std::atomic<std::int32_t> source_instance{-1};
  std::atomic<std::uint32_t> failovers{0};
  std::atomic<std::int64_t> last_failover_seq{-1};
  std::atomic<std::int64_t> last_failover_from_seq{-1};

 private:
  mutable std::mutex refusal_mutex_;
  std::string last_refusal_;
};

// What a reader hands to its consumer: the sample and when it arrived on this host.
template <typename Sample>
struct Received {
  Sample sample;
  std::int64_t receive_system_ns = 0;
  std::int64_t receive_steady_ns = 0;
  // Bytes 2-3 of the writer's GUID prefix: the host that Fast DDS names the writer's machine by.
  std::uint16_t writer_host = 0;
  WriterId writer{};
};

// What a reader checks before a sample reaches anything (validation.hpp has the rules). Check
// runs on the delivering thread; it returns the reason of a refusal, with *field (where given)
// the offending field and its value as text.
template <typename Sample>
class SampleGate {
 public:
  virtual ~SampleGate() = default;
  virtual std::optional<Refusal> Check(const Received<Sample>& r, std::string* field) = 0;
  // The writer is gone (unmatched): the reader may lock onto another.
  virtual void WriterGone(const WriterId& writer) = 0;
  // Where the topic's writer runs a standby: whether r, which Check accepted, is of the
  // instance this reader uses (it is delivered) or of another (the gate keeps it for a
  // failover, see TakeOver).
  virtual bool Use(const Received<Sample>& r) {
    (void)r;
    return true;
  }
  // Whether the reader changes over now (steady clock now_ns) to another instance, the one in
  // use having sent nothing valid for the failover time: the change, with the kept samples it
  // delivers now appended to out, oldest first.
  virtual std::optional<Failover> TakeOver(std::int64_t now_ns,
                                           std::vector<Received<Sample>>& out) {
    (void)now_ns;
    (void)out;
    return std::nullopt;
  }
};

// True for sample types with a step stamp (every per-step type).
template <typename T, typename = void>
struct HasStamp : std::false_type {};
template <typename T>
struct HasStamp<T, std::void_t<decltype(std::declval<const T&>().stamp().seq())>> : std::true_type {
};

// The seq of a sample, -1 for a type without a step stamp.
template <typename Sample>
std::int64_t SeqOf(const Sample& s) {
  if constexpr (HasStamp<Sample>::value) {
    return static_cast<std::int64_t>(
        std::min<std::uint64_t>(s.stamp().seq(), std::uint64_t{1} << 62));
  } else {
    return -1;
  }
}

// A failover that is due now (the reader's poll, with no sample of the standby's to prompt it).
template <typename Sample, typename Deliver>
void TakeOverIfDue(SampleGate<Sample>& gate, ReaderCounters& c, std::int64_t now_ns,
                   Deliver&& deliver) {
  std::vector<Received<Sample>> released;
  const auto f = gate.TakeOver(now_ns, released);
  if (!f) return;
  c.failovers.fetch_add(1);
  c.last_failover_from_seq.store(f->last_seq);
  c.last_failover_seq.store(f->first_seq);
  for (const auto& x : released) {
    c.source_instance.store(f->to, std::memory_order_relaxed);
    deliver(x);
  }
}

// What a reader does with a sample its gate accepted (gate null: none): delivers it where it is
// of the instance in use, else lets the gate keep it and delivers what a failover releases.
template <typename Sample, typename Deliver>
void Route(SampleGate<Sample>* gate, ReaderCounters& c, const Received<Sample>& r,
           Deliver&& deliver) {
  if (gate == nullptr || gate->Use(r)) {
    if constexpr (HasStamp<Sample>::value) {
      c.source_instance.store(r.sample.stamp().instance(), std::memory_order_relaxed);
    }
    deliver(r);
    return;
  }
  TakeOverIfDue(*gate, c, r.receive_steady_ns, deliver);
}

// The newest sample. A consumer that waits for one waits on the reader's Signal.
template <typename Sample>
class Mailbox {
 public:
  // Keeps r unless the mailbox already holds a later step (two threads may take samples of
  // one reader at once: its listener and a poll; the later step must win either way).
  void Put(Received<Sample>&& r) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if constexpr (HasStamp<Sample>::value) {
        if (latest_ && latest_->sample.stamp().seq() > r.sample.stamp().seq()) return;
      }
      latest_ = std::move(r);
      ++version_;
    }
  }
  std::optional<Received<Sample>> Latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }
  std::uint64_t version() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return version_;
  }

 private:
  mutable std::mutex mutex_;
  std::optional<Received<Sample>> latest_;
  std::uint64_t version_ = 0;
};

// Wakes a component's loop when any of its inputs has a new sample; or, with a hook set, runs
// the hook on the delivering thread instead (the loop's steps on the middleware's thread: one
// wake-up per hop, not two).
class Signal {
 public:
  void Notify() {
    generation_.fetch_add(1);
    in_hook_.fetch_add(1);
    if (const auto* hook = hook_.load()) {
      (*hook)();
      in_hook_.fetch_sub(1);
      return;
    }
    in_hook_.fetch_sub(1);
    // Taking the lock orders the notification after a waiter's check of its predicate, so
    // no wake-up is lost between the check and the wait.
    { std::lock_guard<std::mutex> lock(mutex_); }
    cv_.notify_all();
  }
  // How many notifications there have been (a waiter's predicate can ask for a new one).
  std::uint64_t generation() const { return generation_.load(); }
  // Sets (or, with nullptr, clears) the hook; it must outlive its use. Clearing returns once no
  // delivering thread is inside it any more.
  void SetHook(const std::function<void()>* hook) {
    hook_.store(hook);
    if (hook == nullptr) {
      while (in_hook_.load() > 0) std::this_thread::yield();
    }
  }
  // Waits until pred() holds (checked at every notification) or the timeout passes.
  template <typename Pred>
  bool WaitFor(Pred pred, std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return pred(); });
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::atomic<const std::function<void()>*> hook_{nullptr};
  std::atomic<int> in_hook_{0};
  std::atomic<std::uint64_t> generation_{0};
};

}  // namespace shipland::dds
