// "Step on whichever thread delivers": the rounds of a loop run on the thread that delivers the
// sample completing one (the middleware's receive thread: one wake-up per hop instead of two)
// and on the loop's own thread at each tick, never two at once. A delivery that finds another
// thread in a round leaves it a note (pending) to look again before it lets go; a tick waits
// its turn. No lock of ours is held while a sample is taken. Used by the lockstep and the
// triggered realtime loops with timing.step_on: listener (loops.cpp).
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>

#include "shipland/dds/endpoints_common.hpp"

namespace shipland::components {

class DeliveryPump {
 public:
  enum Outcome : int { kRunning = 0, kDone = 1, kFailed = -1 };
  // round() runs what can run now and returns the outcome (kRunning to go on).
  explicit DeliveryPump(std::function<Outcome()> round) : round_(std::move(round)) {}

  // The signal's hook while it lives: every notification is a delivery.
  void HookOnto(dds::Signal& signal) {
    hook_ = [this] { Drive(false); };
    signal.SetHook(&hook_);
  }
  void Deliver() { Drive(false); }
  void Tick() { Drive(true); }
  Outcome outcome() const { return static_cast<Outcome>(outcome_.load()); }
  // Waits up to period for the outcome (or stop()); true once there is one.
  bool WaitFor(std::chrono::nanoseconds period, const std::function<bool()>& stop) {
    return done_.WaitFor([&] { return outcome_.load() != kRunning || stop(); }, period) &&
           outcome_.load() != kRunning;
  }

 private:
  void Drive(bool ticked) {
    pending_.store(true);
    while (pending_.load()) {
      std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
      if (ticked) {
        lock.lock();
      } else if (!lock.try_lock()) {
        return;  // the thread in a round looks again before it lets go
      }
      pending_.store(false);
      if (outcome_.load() == kRunning) {
        const Outcome o = round_();
        if (o != kRunning) outcome_.store(o);
      }
      ticked = false;
    }
    if (outcome_.load() != kRunning) done_.Notify();
  }

  std::function<Outcome()> round_;
  std::function<void()> hook_;
  std::mutex mutex_;
  std::atomic<bool> pending_{false};
  std::atomic<int> outcome_{kRunning};
  dds::Signal done_;
};

}  // namespace shipland::components
