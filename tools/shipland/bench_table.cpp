#include "bench_table.hpp"

#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "fmt/format.h"

namespace shipland::tools {

namespace {

using nlohmann::json;

std::string Verdict(double value, double target) {
  if (value <= target) return "met";
  return fmt::format("missed by {:.0f}%", 100.0 * (value / target - 1.0));
}
// For a figure where more is better (a rate).
std::string VerdictAtLeast(double value, double target) {
  if (value >= target) return "met";
  return fmt::format("{:.0f}% of it", 100.0 * value / target);
}
// The targets the loop is measured against: a lockstep rate, and the realtime state -> command
// latency with the real-time settings (README, "Real-time settings").
constexpr double kLockstepTargetStepsPerS = 5000.0;
constexpr double kRealtimeTargetP50Us = 150.0, kRealtimeTargetP99Us = 400.0;

// The lockstep part: the loop's rate, its critical path and each way of waiting.
void PrintLockstep(const json& r, std::ostringstream& o) {
  const json& l = r["lockstep"];
  o << fmt::format(
      "lockstep, {:.0f} steps: distributed loop {:.0f} steps/s (target >= {:.0f}: {}; with "
      "start-up {:.0f}); shipland sim {:.0f} steps/s (no CSV); sim / distributed {:.0f}x\n",
      l["steps"].get<double>(), l["distributed_steps_per_s"].get<double>(),
      kLockstepTargetStepsPerS,
      VerdictAtLeast(l["distributed_steps_per_s"].get<double>(), kLockstepTargetStepsPerS),
      l["distributed_with_startup_steps_per_s"].get<double>(), l["sim_steps_per_s"].get<double>(),
      l["sim_over_distributed"].get<double>());
  auto hop = [](const json& h) {
    return h["p50_us"].is_null()
               ? std::string("-")
               : fmt::format("p50 {:7.1f} us  p99 {:7.1f} us", h["p50_us"].get<double>(),
                             h["p99_us"].get<double>());
  };
  const json& c = l["critical_path"];
  o << "  critical path per step (publish to publish, one host's steady clock):\n";
  for (const char* k :
       {"step", "plant_hop", "controller_hop", "observer_hop_beside", "estimate_ahead_of_state"}) {
    o << fmt::format("    {:26s} {}\n", k, hop(c[k]));
  }
  for (const auto& [name, w] : c["wakeups_per_step"].items()) {
    o << fmt::format("    {:26s} {:.2f} wake-ups of its loop per step\n", name, w.get<double>());
  }
  if (!c["wakeups_per_step"].empty()) {
    o << "    (a loop's wake-up is a hand-off from the middleware's receive thread; 0 where the\n"
         "     role steps on the delivering thread, timing.step_on: listener)\n";
  }
  if (r.contains("lockstep_waits")) {
    for (const auto& v : r["lockstep_waits"]) {
      o << fmt::format("  waiting by {:12s} {:6.0f} steps/s; step {}; plant hop {}\n",
                       v["wait"].get<std::string>(), v["distributed_steps_per_s"].get<double>(),
                       hop(v["critical_path"]["step"]), hop(v["critical_path"]["plant_hop"]));
    }
  }
}

// One hop, shipland against bare.
void PrintPingpong(const json& p, std::ostringstream& o) {
  o << fmt::format(
      "one hop, QuadrotorState, {} (median of {} rounds):\n"
      "  {:10s} p50 {:8.1f} us   p99 {:8.1f} us   max {:8.1f} us\n"
      "  {:10s} p50 {:8.1f} us   p99 {:8.1f} us   max {:8.1f} us\n"
      "  shipland / bare: p50 {:.2f}x, p99 {:.2f}x  (target <= 1.2x: {})\n",
      p["transport"].get<std::string>(), p["rounds"].size() / (p.contains("secured") ? 3 : 2),
      "shipland", p["shipland"]["p50_us"].get<double>(), p["shipland"]["p99_us"].get<double>(),
      p["shipland"]["max_us"].get<double>(), "bare", p["bare"]["p50_us"].get<double>(),
      p["bare"]["p99_us"].get<double>(), p["bare"]["max_us"].get<double>(),
      p["ratio_p50"].get<double>(), p["ratio_p99"].get<double>(),
      Verdict(p["ratio_p50"].get<double>(), 1.2));
}

// The realtime run: end to end, per input, CPU with and without the monitor.
void PrintRealtime(const json& t, std::ostringstream& o) {
  const json& e = t["end_to_end"];
  o << fmt::format(
      "realtime, {:.0f} s: QuadrotorState publish -> command at the plant over {} commands:\n"
      "  p50 {:.1f} us (target < {:.0f}: {}), p99 {:.1f} us (target < {:.0f}: {}), max {:.1f} "
      "us\n",
      t["horizon_s"].get<double>(), e["commands"].get<std::int64_t>(), e["p50_us"].get<double>(),
      kRealtimeTargetP50Us, Verdict(e["p50_us"].get<double>(), kRealtimeTargetP50Us),
      e["p99_us"].get<double>(), kRealtimeTargetP99Us,
      Verdict(e["p99_us"].get<double>(), kRealtimeTargetP99Us), e["max_us"].get<double>());
  o << fmt::format("  {:30s} {:22s} {:>9s} {:>9s} {:>10s} {:>10s} {:>10s}\n", "TOPIC", "CONSUMER",
                   "RECEIVED", "DEADLINE", "p50 us", "p99 us", "max us");
  for (const auto& i : t["inputs"]) {
    o << fmt::format("  {:30s} {:22s} {:>9} {:>9} {:>10.1f} {:>10.1f} {:>10.1f}\n",
                     i["topic"].get<std::string>(), i["consumer"].get<std::string>(),
                     i["received"].get<std::uint64_t>(), i["deadline_missed"].get<std::uint64_t>(),
                     i["latency_p50_us"].get<double>(), i["latency_p99_us"].get<double>(),
                     i["latency_max_us"].get<double>());
  }
  o << fmt::format("  deadline misses in all: {} (target 0)\n",
                   t["deadline_missed_total"].get<std::uint64_t>());
  o << fmt::format("  {:22s} {:>14s} {:>14s} {:>10s}   (target < +5%)\n", "CPU % of a core",
                   "no monitor", "monitor", "change");
  for (const auto& c : t["components"]) {
    auto num = [](const json& v, const char* f) {
      return v.is_null() ? std::string("-") : fmt::format(f, v.get<double>());
    };
    o << fmt::format("  {:22s} {:>14s} {:>14s} {:>10s}\n", c["name"].get<std::string>(),
                     num(c["cpu_percent_without_monitor"], "{:.1f}"),
                     num(c["cpu_percent_with_monitor"], "{:.1f}"),
                     c["monitor_overhead"].is_null()
                         ? std::string("-")
                         : fmt::format("{:+.1f}%", 100.0 * c["monitor_overhead"].get<double>()));
  }
}

// DDS Security: the secured runs against the unsecured ones of this run.
void PrintSecured(const json& r, std::ostringstream& o) {
  o << "DDS Security (" << r["security"].get<std::string>()
    << "), secured against unsecured in this run:\n";
  if (r.contains("pingpong") && r["pingpong"].contains("secured")) {
    const json& p = r["pingpong"];
    o << fmt::format(
        "  one hop: p50 {:.1f} us against {:.1f} ({:.2f}x), p99 {:.1f} us against {:.1f} "
        "({:.2f}x)  (target < 1.3x: {})\n",
        p["secured"]["p50_us"].get<double>(), p["shipland"]["p50_us"].get<double>(),
        p["secured_over_shipland_p50"].get<double>(), p["secured"]["p99_us"].get<double>(),
        p["shipland"]["p99_us"].get<double>(), p["secured_over_shipland_p99"].get<double>(),
        Verdict(p["secured_over_shipland_p50"].get<double>(), 1.3));
  }
  if (r.contains("lockstep_secured")) {
    const double a = r["lockstep_secured"]["distributed_steps_per_s"].get<double>();
    const double b = r["lockstep"]["distributed_steps_per_s"].get<double>();
    o << fmt::format("  lockstep: {:.0f} steps/s against {:.0f} ({:.2f}x)\n", a, b, a / b);
  }
  if (r.contains("realtime_secured")) {
    const json& a = r["realtime_secured"];
    const json& b = r["realtime"];
    o << fmt::format(
        "  realtime QuadrotorState -> command: p50 {:.1f} us against {:.1f}, p99 {:.1f} us "
        "against {:.1f}; deadline misses {} against {} (target: none the unsecured run has "
        "not)\n",
        a["end_to_end"]["p50_us"].get<double>(), b["end_to_end"]["p50_us"].get<double>(),
        a["end_to_end"]["p99_us"].get<double>(), b["end_to_end"]["p99_us"].get<double>(),
        a["deadline_missed_total"].get<std::uint64_t>(),
        b["deadline_missed_total"].get<std::uint64_t>());
    std::map<std::string, std::pair<json, json>> cpu;
    for (const auto& c : b["components"]) cpu[c["name"]].first = c["cpu_percent_without_monitor"];
    for (const auto& c : a["components"]) cpu[c["name"]].second = c["cpu_percent_without_monitor"];
    for (const auto& [name, v] : cpu) {
      auto num = [](const json& x) {
        return x.is_null() ? std::string("-") : fmt::format("{:.1f}", x.get<double>());
      };
      o << fmt::format("  CPU % of a core, {:22s} {:>8s} secured, {:>8s} unsecured\n", name,
                       num(v.second), num(v.first));
    }
  }
}

}  // namespace

void PrintBenchTable(const json& r) {
  std::ostringstream o;
  o << "\nshipland bench (" << r["scenario"].get<std::string>() << ")\n";
  if (r.contains("pingpong")) PrintPingpong(r["pingpong"], o);
  if (r.contains("lockstep")) PrintLockstep(r, o);
  if (r.contains("realtime")) PrintRealtime(r["realtime"], o);
  if (r["security"] != "none") PrintSecured(r, o);
  std::cout << o.str() << std::flush;
}

}  // namespace shipland::tools
