// What every transport of samples shares (endpoints.hpp for Fast DDS, loopback.hpp in one
// process): counters, the received sample with its times, the latest-value mailbox and the
// signal that wakes a component's loop.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <type_traits>
#include <utility>

#include "shipland/dds/clock.hpp"
#include "shipland/dds/latency_histogram.hpp"

namespace shipland::dds {

struct WriterCounters {
  std::atomic<std::uint64_t> published{0};
  std::atomic<std::uint32_t> offered_deadline_missed{0};
  std::atomic<std::int32_t> matched{0};
};

struct ReaderCounters {
  std::atomic<std::uint64_t> received{0};
  std::atomic<std::uint32_t> requested_deadline_missed{0};
  std::atomic<std::uint32_t> samples_lost{0};
  std::atomic<std::uint32_t> liveliness_changes{0};
  std::atomic<std::int32_t> matched{0};
};

// What a reader hands to its consumer: the sample and when it arrived on this host.
template <typename Sample>
struct Received {
  Sample sample;
  std::int64_t receive_system_ns = 0;
  std::int64_t receive_steady_ns = 0;
  // Bytes 2-3 of the writer's GUID prefix: the host that Fast DDS names the writer's machine by.
  std::uint16_t writer_host = 0;
};

// True for sample types with a step stamp (every per-step type).
template <typename T, typename = void>
struct HasStamp : std::false_type {};
template <typename T>
struct HasStamp<T, std::void_t<decltype(std::declval<const T&>().stamp().seq())>> : std::true_type {
};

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

// Wakes a component's loop when any of its inputs has a new sample.
class Signal {
 public:
  void Notify() {
    // Taking the lock orders the notification after a waiter's check of its predicate, so
    // no wake-up is lost between the check and the wait.
    { std::lock_guard<std::mutex> lock(mutex_); }
    cv_.notify_all();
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
};

}  // namespace shipland::dds
