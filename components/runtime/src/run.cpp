// A role's whole run, generic over the four roles: lockstep on Role::Step, realtime on
// Role::StepLive (paced, or on its trigger), the outputs of each step published on their
// topics, the role's reports logged and its figures in the status.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "shipland/components/component.hpp"
#include "shipland/dds/clock.hpp"

namespace shipland::components {

// The role's reports: log lines and status figures.
class Component::Reporter final : public sim::RoleReport {
 public:
  explicit Reporter(Component& c) : c_(c), t0_ns_(dds::SteadyNowNs()) {}
  void Note(sim::NoteLevel level, const char* text) override {
    static constexpr spdlog::level::level_enum kLevels[] = {
        spdlog::level::debug, spdlog::level::info, spdlog::level::warn, spdlog::level::err};
    spdlog::log(kLevels[static_cast<int>(level)], "{}", text);
  }
  void Figure(const char* name, double value) override { c_.SetFigure(name, value); }
  double loop_s() const override { return static_cast<double>(dds::SteadyNowNs() - t0_ns_) * 1e-9; }

 private:
  Component& c_;
  std::int64_t t0_ns_;
};

// One live step's inputs, gathered from the component's inputs, and its outputs published.
class Component::LiveStepper final : public sim::LiveHistory, public sim::LiveOut {
 public:
  explicit LiveStepper(Component& c) : c_(c) {}

  bool At(sim::StepSlot slot, std::int64_t k, sim::StepSamples& into) const override {
    for (const auto& in : c_.ports_->inputs()) {
      if (in->slot() == slot && in->PutAt(k, into)) return true;
    }
    return false;
  }
  void Publish(const sim::StepSamples& out) override { c_.ports_->Emit(out); }
  void Used(sim::StepSlot slot) override { used_ |= 1u << static_cast<unsigned>(slot); }

  // The samples of step k (a trigger's, or -1 for none) as each input's pick gives them.
  const sim::LiveSamples& Gather(std::int64_t k, bool publish, InputBase* trigger) {
    in_ = sim::StepSamples{};
    live_ = sim::LiveSamples{};
    used_ = 0;
    live_.k = k;
    live_.now_s = static_cast<double>(dds::SteadyNowNs()) * 1e-9;
    live_.publish = publish;
    live_.in = &in_;
    live_.history = this;
    using Pick = sim::topology::Pick;
    for (const auto& input : c_.ports_->inputs()) {
      if (input->slot() == sim::StepSlot::kNone) continue;
      sim::LiveInput& l = live_.inputs[static_cast<int>(input->slot())];
      const Pick pick = input->spec().pick;
      if (input.get() == trigger) {
        input->GivePending(in_, l);
      } else if (trigger != nullptr && pick == Pick::kSameStep) {
        input->GiveAt(k, in_, l);
      } else if (trigger != nullptr && pick == Pick::kStepBefore) {
        if (!input->GiveAt(k - 1, in_, l)) input->GiveNewest(in_, l);
      } else if (trigger == nullptr && input->spec().trigger()) {
        l.view = input->View();  // a tick: the trigger's freshness only
      } else {
        input->GiveNewest(in_, l);
      }
    }
    return live_;
  }
  // After a step: the samples it used are marked so (once each).
  void MarkUsed() {
    for (const auto& in : c_.ports_->inputs()) {
      if (in->slot() != sim::StepSlot::kNone && (used_ >> static_cast<unsigned>(in->slot()) & 1u)) {
        in->MarkGiven();
      }
    }
  }

 private:
  Component& c_;
  sim::StepSamples in_;
  sim::LiveSamples live_;
  unsigned used_ = 0;  // bits by StepSlot
};

int Component::Run(sim::Role& role) {
  transfer_->Bind(role);
  if (!Start()) return 1;
  spdlog::info("{} mode, {} steps of {} s{}", mode(), steps(), config_.scenario.sim.control_dt_s,
               role.Describe());
  Reporter report(*this);
  for (const auto& [name, value] : role.Figures()) SetFigure(name, value);
  bool ok = false;
  if (lockstep()) {
    ok = RunLockstepRole(role, report);
  } else if (sim::topology::Role(name_).paced_in_realtime) {
    ok = RunPacedRole(role, report);
  } else {
    ok = RunTriggeredRole(role, report);
  }
  for (const auto& [name, value] : role.Figures()) SetFigure(name, value);
  if (ok) ReportRoundTrip();
  return End(ok, role.Failure());
}

// Step n of the role on each input's sample of step n - lag (checked to be that one); a fault
// stops the run before the step's outputs are published.
bool Component::RunLockstepRole(sim::Role& role, sim::RoleReport& report) {
  if (!RejoinIfAsked()) return false;
  return RunLockstep([&](std::int64_t n) {
    sim::StepSamples in, out;
    std::string why;
    for (const auto& input : ports_->inputs()) {
      if (!input->GatherForStep(n, in, &why)) {
        spdlog::error("{}: {}", name_, why);
        return false;
      }
    }
    if (!role.Step(n, in, out)) {
      spdlog::error("{}", role.NoOutput(n));
      return false;
    }
    role.Report(report);
    if (const std::string fault = role.Fault(); !fault.empty()) {
      spdlog::error("{}", fault);
      return false;
    }
    ports_->Emit(out);
    Answered(n);
    return true;
  });
}

// Step n at the control period (or unpaced, Role::Paced); after a stall the steps past are
// stepped without publishing.
bool Component::RunPacedRole(sim::Role& role, sim::RoleReport& report) {
  LiveStepper live(*this);
  auto step = [&](std::int64_t n, bool publish) {
    if (!role.StepLive(live.Gather(n, publish, nullptr), live)) {
      spdlog::error("{}", role.NoOutput(n));
      return false;
    }
    live.MarkUsed();
    role.Report(report);
    if (const std::string fault = role.Fault(); !fault.empty()) {
      spdlog::error("{}", fault);
      return false;
    }
    return true;
  };
  return RunPaced([&](std::int64_t n) { return step(n, true); }, role.Paced(),
                  [&](std::int64_t n) { return step(n, false); });
}

// On each wake-up: the trigger's pending samples in order (kNewestOfBatch: the newest only),
// each not yet answered stepped with the others as their picks give them; one whose
// same-step partner has not come waits for it (its arrival wakes the loop), one whose partner
// was lost is passed over. With none stepped, a step with no trigger (the ladder's clock).
bool Component::RunTriggeredRole(sim::Role& role, sim::RoleReport& report) {
  using Pick = sim::topology::Pick;
  InputBase* trigger = nullptr;
  const InputBase* answers = nullptr;
  std::vector<const InputBase*> partners;  // kSameStep
  const char* answers_topic = sim::topology::Role(name_).answers;
  for (const auto& in : ports_->inputs()) {
    if (in->spec().trigger()) trigger = in.get();
    if (in->spec().pick == Pick::kSameStep) partners.push_back(in.get());
    if (answers_topic != nullptr && in->topic() == answers_topic) answers = in.get();
  }
  if (trigger == nullptr || answers == nullptr) {
    throw std::logic_error(name_ +
                           ": a triggered role needs its trigger and the states it answers "
                           "bound (sim/topology.cpp)");
  }
  const bool newest_only = trigger->spec().pick == Pick::kNewestOfBatch;
  const double end_wait_s = role.EndWaitS();
  LiveStepper live(*this);
  std::int64_t answered = -1;
  auto fail = [&](const std::string& why) {
    spdlog::error("{}", why);
    return Loop::kFailed;
  };
  const auto tick = std::chrono::nanoseconds(dds::SecondsToNs(config_.scenario.sim.control_dt_s));
  return RunWoken(
      [&] {
        answered = std::max(answered, first_step_ - 1);  // a rejoin: its state's step
        trigger->TakePending(newest_only);
        bool stepped = false;
        for (; trigger->Pending() > 0; trigger->PopPending()) {
          const std::int64_t k = trigger->PendingSeq();
          if (k <= answered) continue;  // a repeat
          bool wait = false, lost = false;
          for (const InputBase* p : partners) {
            if (p->Holds(k)) continue;
            (p->LatestSeq() < k ? wait : lost) = true;
          }
          if (wait) break;  // overtaken: the partner's arrival wakes the loop again
          if (lost) continue;
          if (!role.StepLive(live.Gather(k, true, trigger), live)) return fail(role.NoOutput(k));
          live.MarkUsed();
          role.Report(report);
          stepped = true;
          answered = k;
          Answered(k);
        }
        if (!stepped) {
          if (!role.StepLive(live.Gather(-1, true, nullptr), live)) return fail(role.NoOutput(-1));
          role.Report(report);
        }
        if (const std::string fault = role.Fault(); !fault.empty()) return fail(fault);
        return AnswersEnd(answers->View(), answers->topic(), end_wait_s);
      },
      tick);
}

void Component::ReportRoundTrip() {
  for (const auto& in : ports_->inputs()) {
    if (!in->spec().round_trip) continue;
    const dds::LatencyWindow w = in->round_trip().Drain();
    if (w.total == 0) continue;
    const double p50 = dds::LatencyQuantileUs(w.counts, 0.5, w.max_us);
    const double p99 = dds::LatencyQuantileUs(w.counts, 0.99, w.max_us);
    SetFigure("state_to_command_commands", static_cast<double>(w.total));
    SetFigure("state_to_command_p50_us", p50);
    SetFigure("state_to_command_p99_us", p99);
    SetFigure("state_to_command_max_us", w.max_us);
    spdlog::info(
        "state->command latency over {} commands: p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us",
        w.total, p50, p99, w.max_us);
  }
}

}  // namespace shipland::components
