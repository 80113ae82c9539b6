// Helpers the component mains share: the seq of a mailbox's newest sample, a backlog of every
// sample in arrival order, and pacing on the steady clock for realtime mode.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include "shipland/dds/endpoints.hpp"

namespace shipland::components {

// Seq of the newest sample in the reader's mailbox, or -1 if none arrived yet.
template <typename Reader>
std::int64_t LatestSeq(Reader& r) {
  const auto latest = r.mailbox().Latest();
  return latest ? static_cast<std::int64_t>(latest->sample.stamp().seq()) : -1;
}

// Every sample of an input in order, filled by the reader's tap (middleware thread) and emptied
// by the loop, so that a loop woken late still handles each step instead of the newest alone.
// Bounded: past capacity the oldest is dropped and counted.
template <typename Sample>
class Backlog {
 public:
  explicit Backlog(std::size_t capacity = 1000) : capacity_(capacity) {}
  void Push(const dds::Received<Sample>& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(r);
    if (queue_.size() > capacity_) {
      queue_.pop_front();
      ++dropped_;
    }
  }
  bool empty() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.empty();
  }
  // Moves everything queued into out (cleared first), oldest first.
  void TakeAll(std::deque<dds::Received<Sample>>& out) {
    out.clear();
    std::lock_guard<std::mutex> lock(mutex_);
    out.swap(queue_);
  }
  std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }

 private:
  mutable std::mutex mutex_;
  std::deque<dds::Received<Sample>> queue_;
  std::size_t capacity_;
  std::uint64_t dropped_ = 0;
};

// Ticks at a fixed period on the steady clock; a late tick is not made up for twice.
class Pacer {
 public:
  explicit Pacer(double period_s)
      : period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(period_s))),
        next_(std::chrono::steady_clock::now()) {}
  void Wait() {
    std::this_thread::sleep_until(next_);
    next_ += period_;
  }

 private:
  std::chrono::steady_clock::duration period_;
  std::chrono::steady_clock::time_point next_;
};

}  // namespace shipland::components
