// The loops of the two timing modes: lockstep steps, paced realtime steps, woken realtime steps,
// and the end of a binding.
#include "shipland/components/component.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

#include "delivery_pump.hpp"
#include "shipland/dds/clock.hpp"

namespace shipland::components {

bool Component::StepOnce(std::int64_t n, const std::function<bool(std::int64_t)>& step) {
  if (const InputBase* in = ports_->RefusedInput()) {
    spdlog::error(
        "{}: step {}: a {} sample was refused ({}): a lockstep run cannot go on without it "
        "(the loop diverged, or a component is misconfigured)",
        name_, n, in->topic(), in->counters().LastRefusal());
    return false;
  }
  if (!step(n)) return false;
  last_step_ = n;
  return true;
}

bool Component::RunLockstep(const std::function<bool(std::int64_t)>& step) {
  const double rate_hz = config_.timing.lockstep_max_rate_hz;
  if (StepsOnListener() && rate_hz <= 0.0) return RunLockstepOnListener(step);
  const std::int64_t t0_ns = dds::SteadyNowNs();
  for (std::int64_t n = first_step_; n <= steps(); ++n) {
    if (!WaitUntil([this, n] { return ports_->InputsReady(n); },
                   "the inputs of step " + std::to_string(n))) {
      return false;
    }
    if (rate_hz > 0.0) {  // timing.lockstep_max_rate_hz: not before its time on the pace
      const auto due_ns =
          t0_ns + static_cast<std::int64_t>(static_cast<double>(n - first_step_) * 1e9 / rate_hz);
      while (dds::SteadyNowNs() < due_ns && !StopRequested()) dds::SleepUntilSteadyNs(due_ns);
      if (StopRequested()) return false;
    }
    if (!StepOnce(n, step)) return false;
  }
  return true;
}

// The same steps on whichever thread delivers the sample that completes a step's inputs
// (DeliveryPump). This thread waits for the end, and after a poll period without a
// notification takes what the readers hold.
bool Component::RunLockstepOnListener(const std::function<bool(std::int64_t)>& step) {
  if (first_step_ > steps()) return true;  // rejoined after the last step
  std::int64_t next = first_step_;         // in a round only
  std::atomic<std::int64_t> stepped{first_step_ - 1};
  DeliveryPump pump([&] {
    while (ports_->InputsReady(next)) {
      if (!StepOnce(next, step)) return DeliveryPump::kFailed;
      stepped.store(next);
      if (++next > steps()) return DeliveryPump::kDone;
    }
    return DeliveryPump::kRunning;
  });
  pump.HookOnto(signal_);
  pump.Tick();  // what arrived before the hook, and step 0
  const std::int64_t timeout_ns = dds::SecondsToNs(config_.timing.startup_timeout_s);
  std::int64_t last_progress_ns = dds::SteadyNowNs();
  std::int64_t seen = first_step_ - 1;
  bool timed_out = false;
  while (pump.outcome() == DeliveryPump::kRunning && !StopRequested() && !timed_out) {
    if (pump.WaitFor(PollPeriod(), &Component::StopRequested) || StopRequested()) break;
    for (const auto& in : ports_->inputs())
      in->Poll();  // a notification missed: its hook runs here
    pump.Tick();
    const std::int64_t now_ns = dds::SteadyNowNs();
    if (stepped.load() != seen) {
      seen = stepped.load();
      last_progress_ns = now_ns;
    } else if (now_ns - last_progress_ns > timeout_ns) {
      const std::string never = ports_->NeverHeard();
      std::string behind;  // the inputs the step waits for, with the newest step each holds
      for (const auto& in : ports_->inputs()) {
        if (in->LatestSeq() >= seen + 1 - in->spec().lag) continue;
        behind += fmt::format("{}{} (newest {})", behind.empty() ? "" : ", ", in->topic(),
                              in->LatestSeq());
      }
      spdlog::error("{}: {} for {} s while waiting for the inputs of step {}{}", name_,
                    never.empty() ? "no progress" : "never heard from " + never,
                    config_.timing.startup_timeout_s, seen + 1,
                    behind.empty() ? "" : ": " + behind);
      timed_out = true;
    }
  }
  signal_.SetHook(nullptr);
  if (StopRequested() && pump.outcome() == DeliveryPump::kRunning) {
    spdlog::info("{}: asked to stop while waiting for the inputs of step {}", name_, seen + 1);
  }
  return !timed_out && pump.outcome() == DeliveryPump::kDone;
}

bool Component::RunPaced(const std::function<bool(std::int64_t)>& step, bool paced,
                         const std::function<bool(std::int64_t)>& skip) {
  const std::int64_t period = std::llround(config_.scenario.sim.control_dt_s * 1e9);
  const std::int64_t t0 = dds::SteadyNowNs();
  // Every paced role reports its stalls, whether or not it had one.
  auto report = [this, &skip](bool ok) {
    if (skip) {
      SetFigure("stalls", static_cast<double>(stalls_));
      SetFigure("stalled_steps", static_cast<double>(stalled_steps_));
    }
    return ok;
  };
  for (std::int64_t n = 0; n <= steps() && !StopRequested(); ++n) {
    if (paced) {
      const std::int64_t due = t0 + n * period;
      std::int64_t now = dds::SteadyNowNs();
      while (now < due && !StopRequested()) {
        dds::SleepUntilSteadyNs(due);
        now = dds::SteadyNowNs();
      }
      if (StopRequested()) break;
      // Late (also when the stall came during the sleep, as a SIGSTOP does).
      if (skip && now - due > std::max<std::int64_t>(2 * period, 10'000'000)) {
        // A stall: the step due now is where the vehicles are; the ones in between pass
        // without being published.
        const std::int64_t now_step = std::min<std::int64_t>((now - t0) / period, steps());
        if (now_step > n) {
          ++stalls_;
          stalled_steps_ += now_step - n;
          const double late_ms = static_cast<double>(now - due) * 1e-6;
          spdlog::log(late_ms > 100.0 ? spdlog::level::warn : spdlog::level::debug,
                      "{}: stalled for {:.1f} ms: {} step(s) integrated without publishing", name_,
                      late_ms, now_step - n);
          for (; n < now_step; ++n) {
            if (!skip(n)) return report(false);
          }
        }
      }
    }
    if (!step(n)) return report(false);
    last_step_ = n;
  }
  return report(true);
}

int Component::End(bool ok, const std::string& failure) {
  if (!ok) return 1;
  // How often the loop's thread was woken per step it made (a hop costs the middleware's
  // receive thread a wake-up as well): the figure `shipland bench` reports per component.
  SetFigure("wakeups_per_step", static_cast<double>(wakeups_) /
                                    static_cast<double>(std::max<std::int64_t>(last_step_ + 1, 1)));
  Finish();
  if (!failure.empty()) {
    spdlog::error("{}", failure);
    return 1;
  }
  spdlog::info("{}", EndText());
  return 0;
}

std::string Component::EndText() const {
  const double t = sim::StepTime(config_.scenario, std::max<std::int64_t>(last_step_, 0));
  if (last_step_ >= steps()) return fmt::format("done at t = {} s", t);
  return fmt::format("stopped at step {} (t = {} s) of {}", last_step_, t, steps());
}

bool Component::RunWoken(const std::function<Loop()>& step, std::chrono::nanoseconds tick) {
  // Freshness means something once every input of the same step has been heard from (one of
  // the step before, the controller's estimate, has none before the loop closes); before, the
  // startup timeout is what applies.
  auto heard = [this] {
    for (const auto& in : ports_->inputs()) {
      if (in->spec().lag == 0 && !in->heard()) return false;
    }
    return true;
  };
  if (!WaitUntil(heard, "the first sample of every input")) return StopRequested();
  if (!RejoinIfAsked()) return false;
  if (StepsOnListener()) return RunWokenOnListener(step, tick);
  std::int64_t checks = 0;
  std::uint64_t generation = signal_.generation();
  // A trigger's sample, or one of an input that wakes the loop (sim/topology.hpp).
  auto woken = [&] {
    ++checks;
    return StopRequested() || ports_->TriggerBacklog() || signal_.generation() != generation;
  };
  for (;;) {
    if (!Spin(woken)) {
      checks = 0;
      signal_.WaitFor(woken, tick);
      wakeups_ += std::max<std::int64_t>(checks - 1, 0);  // the first check is before blocking
    }
    if (StopRequested()) return true;
    generation = signal_.generation();  // what comes during the step wakes the next wait
    switch (step()) {
      case Loop::kContinue:
        if (ports_->UpstreamEnded()) return true;
        break;
      case Loop::kDone:
        return true;
      case Loop::kFailed:
        return false;
    }
  }
}

Component::Loop Component::AnswersEnd(const sim::InputView& trigger,
                                      const std::string& trigger_topic, double last_wait_s) const {
  if (last_step_ >= steps()) return Loop::kDone;
  if (trigger.newest_seq >= steps() && trigger.age_s > last_wait_s) {
    spdlog::info("nothing answered the last {} within {} s: done", trigger_topic, last_wait_s);
    return Loop::kDone;
  }
  if (trigger.age_s > config_.timing.startup_timeout_s) {
    spdlog::error("no {} for {:.1f} s (timing.startup_timeout_s): giving up", trigger_topic,
                  trigger.age_s);
    return Loop::kFailed;
  }
  return Loop::kContinue;
}

// RunWoken's steps on the thread that delivers a trigger sample, and on this one at each tick
// without one (the ladder's clock), never two at once (DeliveryPump).
bool Component::RunWokenOnListener(const std::function<Loop()>& step,
                                   std::chrono::nanoseconds tick) {
  DeliveryPump pump([&] {
    switch (step()) {
      case Loop::kContinue:
        return ports_->UpstreamEnded() ? DeliveryPump::kDone : DeliveryPump::kRunning;
      case Loop::kDone:
        return DeliveryPump::kDone;
      case Loop::kFailed:
        break;
    }
    return DeliveryPump::kFailed;
  });
  pump.HookOnto(signal_);
  pump.Deliver();
  while (pump.outcome() == DeliveryPump::kRunning && !StopRequested()) {
    if (pump.WaitFor(tick, &Component::StopRequested)) break;
    pump.Tick();
  }
  signal_.SetHook(nullptr);
  return StopRequested() || pump.outcome() == DeliveryPump::kDone;
}

}  // namespace shipland::components
