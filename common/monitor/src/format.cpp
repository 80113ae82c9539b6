// The monitor's table and JSON of a snapshot (monitor.hpp FormatTable, ToJson).
#include <algorithm>
#include <sstream>
#include <string>

#include "shipland/dds/conversions.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/monitor/monitor.hpp"
#include "shipland/monitor/run_figures.hpp"
#include "shipland/sim/landing.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::monitor {

namespace {
nlohmann::json RefusedJson(const InputView& t) {
  nlohmann::json j = nlohmann::json::object();
  for (int r = 0; r < dds::kRefusalReasons; ++r) {
    j[dds::ToString(static_cast<dds::Refusal>(r))] = t.refused[r];
  }
  return j;
}
}  // namespace

namespace {
// The landing as the controller's and the plant's statuses report it (their figures
// landing_phase, wave_offs, touchdown_*): "landing: FINAL, 1 wave-off" and the touchdown once
// there is one; empty without a landing.
std::string LandingLine(const Snapshot& s) {
  std::string out;
  for (const auto& c : s.components) {
    const auto phase = c.figures.find("landing_phase");
    if (phase == c.figures.end()) continue;
    const int p = static_cast<int>(phase->second);
    const auto w = c.figures.find("wave_offs");
    char b[160];
    std::snprintf(
        b, sizeof(b), "landing: %s, %.0f wave-off(s) (%s)\n",
        p >= 0 && p < sim::kLandingPhases ? sim::ToString(static_cast<sim::LandingPhase>(p)) : "?",
        w != c.figures.end() ? w->second : 0.0, c.name.c_str());
    out += b;
  }
  for (const auto& c : s.components) {
    const auto t = c.figures.find("touchdown_t_s");
    if (t == c.figures.end()) continue;
    const auto sink = c.figures.find("touchdown_sink_mps");
    const auto ok = c.figures.find("touchdown_within_limits");
    char b[160];
    std::snprintf(b, sizeof(b), "touchdown at t = %.3f s: sink %.3f m/s, %s (%s)\n", t->second,
                  sink != c.figures.end() ? sink->second : 0.0,
                  ok != c.figures.end() && ok->second > 0.5 ? "within landing.limits"
                                                            : "OUTSIDE landing.limits",
                  c.name.c_str());
    out += b;
  }
  return out;
}
}  // namespace

namespace {
// A line per input whose reader changed over to another instance of its writer.
std::string FailoverLines(const Snapshot& s) {
  std::ostringstream o;
  for (const auto& t : s.inputs) {
    if (t.failovers == 0) continue;
    o << "~ " << t.consumer << " uses instance " << t.source_instance << " of " << t.topic
      << " after " << t.failovers << " failover(s), the latest from step " << t.last_failover_seq
      << "\n";
  }
  return o.str();
}
}  // namespace

std::string FormatTable(const Snapshot& s, int domain) {
  std::ostringstream o;
  char line[256];
  o << "shipland monitor: domain " << domain << ", window " << s.window_s << " s\n";
  std::snprintf(line, sizeof(line), "%-34s %-16s %8s  %-9s %10s %12s %6s\n", "COMPONENT", "HOST",
                "PID", "STATE", "STATUS AGE", "PUBLISHED", "CPU %");
  o << line;
  for (const auto& c : s.components) {
    std::string age =
        c.status_age_s < 0 ? "never" : std::to_string(c.status_age_s).substr(0, 4) + " s";
    const std::string shown = c.role.empty() ? c.name : c.name + " (" + c.role + ")";
    std::snprintf(line, sizeof(line), "%-34s %-16s %8s  %-9s %10s %12llu %6.1f\n", shown.c_str(),
                  c.host.empty() ? "-" : c.host.c_str(),
                  c.pid ? std::to_string(c.pid).c_str() : "-",
                  c.state == State::kMissing ? "MISSING" : ToString(c.state), age.c_str(),
                  static_cast<unsigned long long>(c.samples_published), c.cpu_percent);
    o << line;
  }
  std::snprintf(line, sizeof(line), "%-30s %-20s %8s %27s %27s %-7s %8s %5s %5s %8s\n", "TOPIC",
                "CONSUMER", "RATE Hz", "LATENCY p50/p99/max us", "AGE AT USE p50/p99/max us",
                "CLOCK", "DEADLINE", "LOST", "LIVE", "REFUSED");
  o << line;
  auto triple = [](double a, double b, double c) {
    char t[64];
    std::snprintf(t, sizeof(t), "%.0f/%.0f/%.0f", a, b, c);
    return std::string(t);
  };
  bool any_cross = false, any_unsynced = false;
  for (const auto& t : s.inputs) {
    const bool cross = t.latency_cross_host || t.age_cross_host;
    any_cross = any_cross || cross;
    any_unsynced = any_unsynced || (cross && !t.clocks_synchronised);
    std::snprintf(line, sizeof(line), "%-30s %-20s %8.1f %27s %27s %-7s %8llu %5llu %5llu %8llu\n",
                  t.topic.c_str(), t.consumer.c_str(), t.rate_hz,
                  t.latency_measured
                      ? triple(t.latency_p50_us, t.latency_p99_us, t.latency_max_us).c_str()
                      : "-",
                  t.used > 0 ? triple(t.age_p50_us, t.age_p99_us, t.age_max_us).c_str() : "-",
                  !cross                  ? "steady"
                  : t.clocks_synchronised ? "system*"
                                          : "unsync!",
                  static_cast<unsigned long long>(t.deadline_missed),
                  static_cast<unsigned long long>(t.samples_lost),
                  static_cast<unsigned long long>(t.liveliness_changes),
                  static_cast<unsigned long long>(t.refused_total));
    o << line;
  }
  o << LandingLine(s) << FailoverLines(s);
  for (const auto& t : s.inputs) {
    if (t.refused_total > 0) {
      o << "! " << t.consumer << " refused " << t.refused_total << " sample(s) of " << t.topic
        << "; the latest: " << t.last_refusal << "\n";
    }
  }
  for (const auto& c : s.components) {
    if (c.impostor_statuses > 0) {
      o << "! " << c.impostor_statuses << " ComponentStatus from " << c.impostor
        << " claiming to be " << c.name << " (pid " << c.pid << " on " << c.host << ") refused\n";
    }
  }
  if (s.scenarios_differ) {
    o << "! the components read different scenario files (digests:";
    for (const auto& c : s.components) {
      if (!c.scenario_digest.empty()) o << " " << c.name << "=" << c.scenario_digest;
    }
    o << ")\n";
  }
  if (any_cross) {
    o << "* cross-host: latency on the system clock, as good as the hosts' clock synchronisation\n";
  }
  if (any_unsynced) {
    o << "! cross-host with clocks the deployment calls unsynchronised: latency and age are "
         "not usable (rates and deadline misses are)\n";
  }
  return o.str();
}

std::string ClockName(bool cross_host, bool clocks_synchronised) {
  if (!cross_host) return "steady";
  return clocks_synchronised ? "system" : "system-unsynchronised";
}

nlohmann::json ToJson(const Snapshot& s) {
  nlohmann::json j;
  j["system_time_ns"] = dds::SystemNowNs();
  j["window_s"] = s.window_s;
  j["any_missing"] = s.any_missing;
  j["any_deadline_missed"] = s.any_deadline_missed;
  j["scenarios_differ"] = s.scenarios_differ;
  for (const auto& c : s.components) {
    j["components"].push_back({{"name", c.name},
                               {"instance", c.instance},
                               {"role", c.role},
                               {"host", c.host},
                               {"pid", c.pid},
                               {"state", ToString(c.state)},
                               {"status_age_s", c.status_age_s},
                               {"samples_published", c.samples_published},
                               {"offered_deadline_missed", c.offered_deadline_missed},
                               {"cpu_time_s", c.cpu_time_s},
                               {"cpu_percent", c.cpu_percent},
                               {"scenario_digest", c.scenario_digest},
                               {"figures", c.figures},
                               {"impostor_statuses", c.impostor_statuses},
                               {"impostor", c.impostor}});
  }
  j["inputs"] = nlohmann::json::array();
  for (const auto& t : s.inputs) {
    j["inputs"].push_back(
        {{"topic", t.topic},
         {"consumer", t.consumer},
         {"rate_hz", t.rate_hz},
         {"latency_measured", t.latency_measured},  // false: the figures below are not taken
         {"latency_us",
          {{"p50", t.latency_p50_us}, {"p99", t.latency_p99_us}, {"max", t.latency_max_us}}},
         {"latency_clock", ClockName(t.latency_cross_host, t.clocks_synchronised)},
         {"age_at_use_us", {{"p50", t.age_p50_us}, {"p99", t.age_p99_us}, {"max", t.age_max_us}}},
         {"age_clock", ClockName(t.age_cross_host, t.clocks_synchronised)},
         {"cross_host", t.latency_cross_host || t.age_cross_host},
         {"clocks_synchronised", t.clocks_synchronised},
         {"received", t.received},
         {"used", t.used},
         {"deadline_missed", t.deadline_missed},
         {"samples_lost", t.samples_lost},
         {"liveliness_changes", t.liveliness_changes},
         {"refused", RefusedJson(t)},
         {"last_refusal", t.last_refusal},
         {"source_instance", t.source_instance},
         {"failovers", t.failovers},
         {"last_failover_seq", t.last_failover_seq}});
  }
  return j;
}

}  // namespace shipland::monitor
