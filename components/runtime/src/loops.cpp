// The loops of the two timing modes: lockstep steps, paced realtime steps, woken realtime steps,
// and the end of a binding.
#include "shipland/components/component.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "shipland/dds/clock.hpp"

namespace shipland::components {

bool Component::RunLockstep(const std::function<bool(std::int64_t)>& step) {
  for (std::int64_t n = 0; n <= steps(); ++n) {
    // Step n needs sample n - lag of every input (sim/topology.cpp).
    // A sample refused for what it holds (NaN, outside the envelope) never comes again: in
    // lockstep the run cannot go on, and says why at once instead of timing out.
    auto refused = [this]() -> const InputBase* {
      for (const auto& in : inputs_) {
        const auto& r = in->counters().refused;
        if (r[static_cast<int>(dds::Refusal::kNotFinite)].load() > 0 ||
            r[static_cast<int>(dds::Refusal::kOutOfEnvelope)].load() > 0) {
          return in.get();
        }
      }
      return nullptr;
    };
    auto ready = [this, n, &refused] {
      if (refused() != nullptr) return true;
      for (const auto& in : inputs_) {
        if (in->LatestSeq() < n - in->spec().lag) return false;
      }
      return true;
    };
    if (!WaitUntil(ready, "the inputs of step " + std::to_string(n))) return false;
    if (const InputBase* in = refused()) {
      spdlog::error(
          "{}: step {}: a {} sample was refused ({}): a lockstep run cannot go on without it "
          "(the loop diverged, or a component is misconfigured)",
          name_, n, in->topic(), in->counters().LastRefusal());
      return false;
    }
    if (!step(n)) return false;
    last_step_ = n;
  }
  return true;
}

bool Component::RunLockstep(
    sim::Role& role,
    const std::function<bool(std::int64_t n, const sim::StepSamples& out)>& publish) {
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
    return publish(n, out);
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
  // Freshness means something once every input has been heard from; before, the startup
  // timeout is what applies.
  if (!WaitUntil([this] { return NeverHeard().empty(); }, "the first sample of every input")) {
    return StopRequested();
  }
  auto backlog = [this] {
    for (const auto& in : inputs_) {
      if (in->spec().trigger && in->HasBacklog()) return true;
    }
    return false;
  };
  for (;;) {
    signal_.WaitFor([&] { return StopRequested() || backlog(); }, tick);
    if (StopRequested()) return true;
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

}  // namespace shipland::components
