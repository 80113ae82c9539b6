// A steady clock that moves only when told to (dds::SetSteadyClock), for unit tests of the
// realtime rules: the test sets the time, the components' loops see it.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>

#include "shipland/dds/clock.hpp"

namespace shipland::dds {

class ManualClock final : public SteadyClock {
 public:
  explicit ManualClock(std::int64_t start_ns) : now_ns_(start_ns) {}
  std::int64_t NowNs() override { return now_ns_.load(); }
  void SleepUntilNs(std::int64_t t_ns) override {
    std::unique_lock<std::mutex> lock(mutex_);
    if (t_ns > sleeping_until_ns_) {
      sleeping_until_ns_ = t_ns;
      cv_.notify_all();
    }
    // A bounded wait in real time: the sleeper checks again whether it is asked to stop.
    cv_.wait_for(lock, std::chrono::milliseconds(20), [&] { return now_ns_.load() >= t_ns; });
  }
  // Waits (real time, up to timeout) until a thread sleeps until t_ns or later: a paced loop
  // has done everything it does before that time.
  bool WaitForSleeper(std::int64_t t_ns, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return sleeping_until_ns_ >= t_ns; });
  }
  void Set(std::int64_t t_ns) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      now_ns_.store(t_ns);
    }
    cv_.notify_all();
  }

 private:
  std::atomic<std::int64_t> now_ns_;
  std::int64_t sleeping_until_ns_ = 0;  // under mutex_
  std::mutex mutex_;
  std::condition_variable cv_;
};

}  // namespace shipland::dds
