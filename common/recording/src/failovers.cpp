// The failovers of a recording (fault_report.cpp's `failovers`): each reader's change of
// instance from its statuses, its cause, and the changes of one cause grouped as one event.
#include "shipland/recording/failovers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "shipland/sim/topology.hpp"

namespace shipland::recording {

std::vector<ReaderSwitch> ReaderSwitches(const RecordingReader& rec) {
  std::vector<ReaderSwitch> out;
  std::map<std::pair<std::string, std::string>, std::pair<std::uint64_t, int>> seen;
  for (const auto& s : rec.ComponentStatuses()) {
    for (const auto& in : s.inputs) {
      if (!in.contains("failovers")) continue;
      const std::string topic = in.value("topic", "");
      auto& [count, source] = seen[{s.component, topic}];
      const auto n = in["failovers"].get<std::uint64_t>();
      const int now = in.value("source_instance", -1);
      if (n > count) {
        // Several failovers between two statuses show as the latest alone.
        out.push_back({s.component, topic, sim::topology::WriterOf(topic), now == 0 ? 1 : 0, now,
                       in.value("last_failover_seq", std::int64_t{0}),
                       in.value("last_failover_from_seq", std::int64_t{-1})});
      }
      count = n;
      source = now;
    }
  }
  return out;
}

// The launch names the process in its detail: "SIGKILL pid N (NAME#standby, the active
// instance)".
std::vector<InstanceFault> InstanceFaults(const RecordingReader& rec, double dt_s) {
  std::vector<InstanceFault> out;
  for (const auto& e : rec.FaultEvents()) {
    const auto kind = e.Kind();
    if (!kind ||
        (*kind != config::FaultSpec::Kind::kKill && *kind != config::FaultSpec::Kind::kFreeze)) {
      continue;
    }
    if (e.detail.rfind("SIGKILL", 0) != 0 && e.detail.rfind("SIGSTOP", 0) != 0) continue;
    const std::string component = sim::topology::SplitInstanceName(e.target).first;
    const bool standby = e.detail.find("(" + component + "#standby,") != std::string::npos;
    out.push_back({e.index, e.kind, component, standby ? 1 : 0,
                   static_cast<std::int64_t>(std::llround(e.at_s / dt_s))});
  }
  return out;
}

namespace {

// Why a reader switched: the scheduled kill or freeze of the instance it left, where one came
// within a second of steps before the switch; else the instance it left was alive but sent
// nothing valid for the failover time (a late sample under load: docs/standby.md).
const InstanceFault* CauseOf(const ReaderSwitch& s, const std::vector<InstanceFault>& faults,
                             std::int64_t window) {
  const InstanceFault* cause = nullptr;
  for (const auto& f : faults) {
    if (f.component == s.component && f.instance == s.from && f.step <= s.first_seq &&
        s.first_seq - f.step <= window && (cause == nullptr || f.step > cause->step)) {
      cause = &f;
    }
  }
  return cause;
}

std::string CauseText(const InstanceFault* f, double dt_s) {
  if (f == nullptr) return "late: its instance sent nothing valid for the failover time";
  return fmt::format("{} of fault {} at {:.3f} s", f->kind, f->index,
                     static_cast<double>(f->step) * dt_s);
}

}  // namespace

nlohmann::json Failovers(const RecordingReader& rec, double dt_s) {
  return GroupFailovers(ReaderSwitches(rec), InstanceFaults(rec, dt_s), dt_s);
}

nlohmann::json GroupFailovers(std::vector<ReaderSwitch> all,
                              const std::vector<InstanceFault>& faults, double dt_s) {
  std::stable_sort(all.begin(), all.end(), [](const ReaderSwitch& a, const ReaderSwitch& b) {
    return a.first_seq < b.first_seq;
  });
  const auto window = static_cast<std::int64_t>(std::llround(1.0 / dt_s));
  std::vector<const InstanceFault*> causes;
  for (const auto& s : all) causes.push_back(CauseOf(s, faults, window));
  nlohmann::json events = nlohmann::json::array();
  std::vector<bool> taken(all.size(), false);
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (taken[i]) continue;
    const ReaderSwitch& a = all[i];
    std::int64_t gap = 0, last_switch = a.first_seq;
    nlohmann::json readers = nlohmann::json::array();
    for (std::size_t k = i; k < all.size(); ++k) {
      const ReaderSwitch& b = all[k];
      if (taken[k] || b.component != a.component || b.to != a.to || causes[k] != causes[i] ||
          b.first_seq - a.first_seq > window) {
        continue;
      }
      taken[k] = true;
      gap = std::max(gap, b.first_seq - b.last_seq - 1);
      last_switch = std::max(last_switch, b.first_seq);
      readers.push_back({{"consumer", b.consumer},
                         {"topic", b.topic},
                         {"switched_at_step", b.first_seq},
                         {"last_step_of_from", b.last_seq},
                         {"cause", CauseText(causes[k], dt_s)}});
    }
    nlohmann::json e = {
        {"t_s", static_cast<double>(a.first_seq) * dt_s},
        {"component", a.component},
        {"from", sim::topology::InstanceName(a.component, a.from)},
        {"to", sim::topology::InstanceName(a.component, a.to)},
        {"cause", CauseText(causes[i], dt_s)},
        {"fault_index", causes[i] != nullptr ? nlohmann::json(causes[i]->index) : nlohmann::json()},
        {"steps_without_valid_sample", gap},
        {"switched_at_step", a.first_seq},
        {"last_reader_switched_at_step", last_switch},
        {"readers", readers}};
    events.push_back(e);
  }
  return events;
}

}  // namespace shipland::recording
