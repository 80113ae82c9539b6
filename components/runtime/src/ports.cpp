// A component's endpoints: the topology's check, discovery, a step's outputs, the inputs'
// readiness and ends.
#include "shipland/components/ports.hpp"

#include <spdlog/spdlog.h>

#include "shipland/dds/clock.hpp"

namespace shipland::components {

void Ports::CheckBound() const {
  for (const auto& spec : sim::topology::InputsOf(name_, mode_, &scenario())) {
    const bool bound = std::any_of(inputs_.begin(), inputs_.end(),
                                   [&](const auto& in) { return in->topic() == spec.topic; });
    if (!bound) throw std::logic_error(name_ + " never bound its input " + spec.topic);
  }
  for (const auto& t : sim::topology::OutputsOf(name_)) {
    const bool bound = std::any_of(outputs_.begin(), outputs_.end(),
                                   [&](const auto& o) { return o.topic == t.name; });
    if (!bound) throw std::logic_error(name_ + " never bound its output " + t.name);
  }
}

bool Ports::WaitForPeers(std::int64_t started_ns, const std::function<bool()>& stop) const {
  // Inputs without a writer, and outputs short of readers, as text (empty when all is there).
  auto missing_writers = [this] {
    std::string out;
    for (const auto& in : inputs_) {
      if (in->counters().matched.load() < 1) out += (out.empty() ? "" : ", ") + in->topic();
    }
    return out;
  };
  auto missing_readers = [this] {
    std::string out;
    for (const auto& o : outputs_) {
      const int n = o.counters->matched.load();
      if (n < o.readers) {
        out += (out.empty() ? "" : ", ") + o.topic + " (" + std::to_string(n) + " of " +
               std::to_string(o.readers) + ")";
      }
    }
    return out;
  };
  const double timeout_s = config_.timing.startup_timeout_s;
  while (!missing_writers().empty() || !missing_readers().empty()) {
    if (stop()) return false;
    if (dds::SteadyNowNs() - started_ns > dds::SecondsToNs(timeout_s)) {
      const std::string where =
          fmt::format("within timing.startup_timeout_s = {} s on {}", timeout_s, transport_.Name());
      if (!missing_writers().empty()) {
        spdlog::error("{}: never heard from {} (no writer discovered {})", name_, missing_writers(),
                      where);
      }
      if (!missing_readers().empty()) {
        spdlog::error("{}: too few readers of {} discovered {}", name_, missing_readers(), where);
      }
      return false;
    }
    dds::SleepUntilSteadyNs(dds::SteadyNowNs() + 5'000'000);
  }
  spdlog::debug("{}: every peer discovered", name_);
  return true;
}

void Ports::Emit(const sim::StepSamples& out) {
  EmitContext ctx;
  for (const auto& in : inputs_) {
    if (in->slot() == sim::StepSlot::kQuadrotor && out.command &&
        in->GivenSeq() == out.command->k) {
      ctx.state_publish_steady_ns = in->GivenPublishSteadyNs();
    }
    if (in->slot() == sim::StepSlot::kVessel) ctx.vessel_seq = in->GivenSeq();
  }
  for (const auto& o : outputs_) {
    if (o.emit) o.emit(out, ctx);
  }
}

void Ports::WaitForAcknowledgments(double wait_s) const {
  for (const auto& out : outputs_) {
    if (!out.wait_for_acks(wait_s)) {
      spdlog::warn("{}: not every reader acknowledged the last samples within {} s", name_, wait_s);
    }
  }
}

std::string Ports::NeverHeard() const {
  std::string out;
  for (const auto& in : inputs_) {
    if (!in->heard()) out += (out.empty() ? "" : ", ") + in->topic();
  }
  return out;
}

// A sample refused for what it holds (NaN, outside the envelope) never comes again: in
// lockstep the run cannot go on, and says why at once instead of timing out.
const InputBase* Ports::RefusedInput() const {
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
bool Ports::InputsReady(std::int64_t n) const {
  if (RefusedInput() != nullptr) return true;
  for (const auto& in : inputs_) {
    if (in->LatestSeq() < n - in->spec().lag) return false;
  }
  return true;
}

bool Ports::TriggerBacklog() const {
  for (const auto& in : inputs_) {
    if (in->spec().trigger() && in->HasBacklog()) return true;
  }
  return false;
}

bool Ports::UpstreamEnded() const {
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

}  // namespace shipland::components
