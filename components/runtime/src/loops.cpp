// The loops of the two timing modes: lockstep steps, paced realtime steps, woken realtime steps,
// and the end of a binding.
#include "shipland/components/component.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

#include "shipland/dds/clock.hpp"

namespace shipland::components {

// A sample refused for what it holds (NaN, outside the envelope) never comes again: in
// lockstep the run cannot go on, and says why at once instead of timing out.
const InputBase* Component::RefusedInput() const {
  for (const auto& in : inputs_) {
    const auto& r = in->counters().refused;
    if (r[static_cast<int>(dds::Refusal::kNotFinite)].load() > 0 ||
        r[static_cast<int>(dds::Refusal::kOutOfEnvelope)].load() > 0) {
      return in.get();
    }
  }
  return nullptr;
}

// Step n needs sample n - lag of every input (sim/topology.cpp), or an input refused one.
bool Component::InputsReady(std::int64_t n) const {
  if (RefusedInput() != nullptr) return true;
  for (const auto& in : inputs_) {
    if (in->LatestSeq() < n - in->spec().lag) return false;
  }
  return true;
}

bool Component::StepOnce(std::int64_t n, const std::function<bool(std::int64_t)>& step) {
  if (const InputBase* in = RefusedInput()) {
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
    if (!WaitUntil([this, n] { return InputsReady(n); },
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

// The same steps on whichever thread delivers the sample that completes a step's inputs (the
// middleware's receive thread, one wake-up per hop instead of two), never two at once: a
// delivery that finds another thread stepping leaves it a note (pending) to look again before
// it lets go. No lock of ours is held while a sample is taken. This thread waits for the end,
// and after a poll period without a notification takes what the readers hold.
bool Component::RunLockstepOnListener(const std::function<bool(std::int64_t)>& step) {
  if (first_step_ > steps()) return true;  // rejoined after the last step
  std::mutex step_mutex;
  std::int64_t next = first_step_;  // under step_mutex
  std::atomic<bool> pending{false};
  std::atomic<int> outcome{0};  // 0 running, 1 done, -1 failed
  std::atomic<std::int64_t> stepped{first_step_ - 1};
  dds::Signal done;
  const std::function<void()> pump = [&] {
    pending.store(true);
    while (pending.load()) {
      std::unique_lock<std::mutex> lock(step_mutex, std::try_to_lock);
      if (!lock.owns_lock()) return;  // the thread stepping looks again before it lets go
      pending.store(false);
      while (outcome.load() == 0 && InputsReady(next)) {
        if (!StepOnce(next, step)) {
          outcome.store(-1);
        } else {
          stepped.store(next);
          if (++next > steps()) outcome.store(1);
        }
      }
    }
    if (outcome.load() != 0) done.Notify();
  };
  signal_.SetHook(&pump);
  pump();  // what arrived before the hook, and step 0
  const std::int64_t timeout_ns = dds::SecondsToNs(config_.timing.startup_timeout_s);
  std::int64_t last_progress_ns = dds::SteadyNowNs();
  std::int64_t seen = first_step_ - 1;
  while (outcome.load() == 0 && !StopRequested()) {
    done.WaitFor([&] { return outcome.load() != 0 || StopRequested(); }, PollPeriod());
    if (outcome.load() != 0 || StopRequested()) break;
    for (const auto& in : inputs_) in->Poll();  // a notification missed: its hook runs here
    pump();
    const std::int64_t now_ns = dds::SteadyNowNs();
    if (stepped.load() != seen) {
      seen = stepped.load();
      last_progress_ns = now_ns;
    } else if (now_ns - last_progress_ns > timeout_ns) {
      const std::string never = NeverHeard();
      std::string behind;  // the inputs the step waits for, with the newest step each holds
      for (const auto& in : inputs_) {
        if (in->LatestSeq() >= seen + 1 - in->spec().lag) continue;
        behind += fmt::format("{}{} (newest {})", behind.empty() ? "" : ", ", in->topic(),
                              in->LatestSeq());
      }
      spdlog::error("{}: {} for {} s while waiting for the inputs of step {}{}", name_,
                    never.empty() ? "no progress" : "never heard from " + never,
                    config_.timing.startup_timeout_s, seen + 1,
                    behind.empty() ? "" : ": " + behind);
      outcome.store(-1);
    }
  }
  signal_.SetHook(nullptr);
  if (StopRequested() && outcome.load() == 0) {
    spdlog::info("{}: asked to stop while waiting for the inputs of step {}", name_, seen + 1);
  }
  return outcome.load() == 1;
}

bool Component::RunLockstep(
    sim::Role& role,
    const std::function<bool(std::int64_t n, const sim::StepSamples& out)>& publish) {
  transfer_->Bind(role);
  if (!RejoinIfAsked()) return false;
  return RunLockstep([&](std::int64_t n) {
    sim::StepSamples in, out;
    std::string why;
    for (const auto& input : inputs_) {
      if (!input->GatherForStep(n, in, &why)) {
        spdlog::error("{}: {}", name_, why);
        return false;
      }
    }
    if (!role.Step(n, in, out)) {
      spdlog::error("{}", role.NoOutput(n));
      return false;
    }
    if (!publish(n, out)) return false;
    Answered(n);
    return true;
  });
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

bool Component::UpstreamEnded() const {
  if (inputs_.empty()) return false;
  for (const auto& in : inputs_) {
    if (!in->heard() || in->counters().matched.load() > 0) return false;
    if (in->LatestSeq() < steps() - kEndSlackSteps) return false;
  }
  if (!said_upstream_ended_) {
    said_upstream_ended_ = true;
    std::string newest;
    for (const auto& in : inputs_) {
      newest += (newest.empty() ? "" : ", ") + in->topic() + " " + std::to_string(in->LatestSeq());
    }
    spdlog::info(
        "{}: every writer of its inputs has ended (newest: {} of {} steps); not waiting for the "
        "samples lost on the way",
        name_, newest, steps());
  }
  return true;
}

bool Component::RunWoken(const std::function<Loop()>& step, std::chrono::nanoseconds tick) {
  // Freshness means something once every input of the same step has been heard from (one of
  // the step before, the controller's estimate, has none before the loop closes); before, the
  // startup timeout is what applies.
  auto heard = [this] {
    for (const auto& in : inputs_) {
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
    return StopRequested() || TriggerBacklog() || signal_.generation() != generation;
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
        if (UpstreamEnded()) return true;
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

bool Component::TriggerBacklog() const {
  for (const auto& in : inputs_) {
    if (in->spec().trigger && in->HasBacklog()) return true;
  }
  return false;
}

// RunWoken's steps on the thread that delivers a trigger sample, and on this one at each tick
// without one (the ladder's clock), never two at once: as RunLockstepOnListener, a delivery that
// finds a step running leaves a note for it; a tick waits its turn.
bool Component::RunWokenOnListener(const std::function<Loop()>& step,
                                   std::chrono::nanoseconds tick) {
  std::mutex step_mutex;
  std::atomic<bool> pending{false};
  std::atomic<int> outcome{0};  // 0 running, 1 done, -1 failed
  dds::Signal done;
  auto once = [&] {
    switch (step()) {
      case Loop::kContinue:
        if (UpstreamEnded()) outcome.store(1);
        break;
      case Loop::kDone:
        outcome.store(1);
        break;
      case Loop::kFailed:
        outcome.store(-1);
        break;
    }
  };
  // ticked: a tick (this thread, waiting its turn); else a delivery (trying, leaving a note).
  auto drive = [&](bool ticked) {
    pending.store(true);
    while (pending.load()) {
      std::unique_lock<std::mutex> lock(step_mutex, std::defer_lock);
      if (ticked) {
        lock.lock();
      } else if (!lock.try_lock()) {
        return;  // the thread stepping looks again before it lets go
      }
      pending.store(false);
      // Every notification is a trigger's sample or one that wakes the loop.
      if (outcome.load() == 0) once();
      ticked = false;
    }
    if (outcome.load() != 0) done.Notify();
  };
  const std::function<void()> pump = [&] { drive(false); };
  signal_.SetHook(&pump);
  pump();
  while (outcome.load() == 0 && !StopRequested()) {
    if (done.WaitFor([&] { return outcome.load() != 0 || StopRequested(); }, tick)) break;
    drive(true);
  }
  signal_.SetHook(nullptr);
  return StopRequested() || outcome.load() == 1;
}

}  // namespace shipland::components
