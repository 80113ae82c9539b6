// `shipland bench`: the distributed system's performance figures, measured in one run.
//  (a) one DDS hop of a QuadrotorState between two processes through shipland's endpoints, and
//      the same hop with bare Fast DDS (same QoS profiles, same transports), interleaved in
//      rounds, as a ratio;
//  (b) the lockstep loop's steps per second on the scenario against `shipland sim`'s;
//  (c) a realtime run: latency from a QuadrotorState's publish to the plant's receipt of the
//      command computed from it, every consumer's publish->receive latency, deadline misses
//      per topic, and each component's CPU use without and then with `shipland monitor`
//      attached (the monitor joins halfway through the run).
// Prints a table and writes DIR/bench.json. Nothing here passes or fails on a time.
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "ShiplandTypes.h"
#include "commands.hpp"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/fastdds_log.hpp"
#include "shipland/dds/latency_histogram.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/launch/process.hpp"
#include "shipland/monitor/monitor.hpp"
#include "shipland/recording/reader.hpp"
#include "shipland/resources/resources.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::tools {

namespace {

using launch::Child;
using launch::ClaimFreeDomain;
using launch::DescribeExit;
using launch::ProcessSet;

using Clock = std::chrono::steady_clock;
using nlohmann::json;

struct BenchOptions {
  std::string scenario = "configs/paper.yaml";
  std::string out = "out/bench";
  std::vector<std::string> parts = {"pingpong", "lockstep", "realtime"};
  int pings = 3000;
  int rounds = 4;
  std::optional<double> horizon_s;
  std::string qos;
  std::string security_dir, security_mode;  // DDS Security for every process of the bench
};

std::vector<std::string> With(std::vector<std::string> argv, const std::vector<std::string>& more) {
  argv.insert(argv.end(), more.begin(), more.end());
  return argv;
}

// Runs a child to its end (or kills it after timeout_s); its exit status as waitpid gives it.
int RunToEnd(ProcessSet& procs, const std::string& name, const std::vector<std::string>& argv,
             const std::string& log, double timeout_s) {
  Child& c = procs.Start(name, argv, log);
  const auto by = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (!c.exited) {
    procs.Poll();
    if (c.exited) break;
    if (Clock::now() > by) {
      spdlog::error("{} still running after {:.0f} s: stopping it (see {})", name, timeout_s, log);
      procs.Stop(c, std::chrono::milliseconds(3000));
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return c.status;
}

bool Succeeded(int status) {
  return status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The scenario with another horizon, written into the bench's directory (file paths in it made
// absolute, as they were relative to the original).
std::string ScenarioWithHorizon(const std::string& scenario, double horizon_s,
                                const std::filesystem::path& dir) {
  YAML::Node root = YAML::LoadFile(scenario);
  root["simulation"]["horizon_s"] = horizon_s;
  const auto base = std::filesystem::absolute(scenario).parent_path();
  if (root["vessel"] && root["vessel"]["source"] && root["vessel"]["source"]["file"]) {
    const std::filesystem::path f = root["vessel"]["source"]["file"].as<std::string>();
    if (f.is_relative()) root["vessel"]["source"]["file"] = (base / f).string();
  }
  const auto path = dir / "scenario.yaml";
  std::ofstream(path) << YAML::Dump(root) << "\n";
  return path.string();
}

// (a) Ping-pong, rounds of shipland and bare interleaved so that both see the same machine.
json BenchPingPong(const BenchOptions& o, int domain, const std::filesystem::path& dir,
                   ProcessSet& procs) {
  const std::string exe = resources::ExecutableDir() + "/shipland_pingpong";
  json rounds = json::array();
  std::map<std::string, std::vector<double>> p50, p99, max;
  bool data_sharing = false;
  for (int r = 0; r < o.rounds; ++r) {
    std::vector<std::string> variants = {"shipland", "bare"};
    if (!o.security_dir.empty()) variants.push_back("secured");  // shipland's, with credentials
    for (const std::string& impl : variants) {
      spdlog::info("bench: ping-pong round {}/{} ({}, {} round trips)", r + 1, o.rounds, impl,
                   o.pings);
      const std::vector<std::string> common =
          With({"--impl", impl == "secured" ? "shipland" : impl, "--domain", std::to_string(domain),
                "--qos", o.qos},
               impl == "secured" ? std::vector<std::string>{"--security", o.security_dir,
                                                            "--security-mode", o.security_mode}
                                 : std::vector<std::string>{});
      std::vector<std::string> pong = {exe, "--role", "pong"};
      pong.insert(pong.end(), common.begin(), common.end());
      const auto tag = impl + "_" + std::to_string(r + 1);
      Child& pong_child = procs.Start("pong", pong, (dir / ("pong_" + tag + ".log")).string());
      const auto result = dir / ("ping_" + tag + ".json");
      std::vector<std::string> ping = {
          exe, "--role", "ping", "--count", std::to_string(o.pings), "--out", result.string()};
      ping.insert(ping.end(), common.begin(), common.end());
      const int status =
          RunToEnd(procs, "ping", ping, (dir / ("ping_" + tag + ".log")).string(), 120.0);
      procs.Stop(pong_child, std::chrono::milliseconds(3000));
      if (!Succeeded(status)) {
        throw std::runtime_error("ping-pong (" + impl + ") failed: see " +
                                 (dir / ("ping_" + tag + ".log")).string());
      }
      json j = json::parse(ReadFile(result.string()));
      j["round"] = r + 1;
      p50[impl].push_back(j["one_hop_us"]["p50"]);
      p99[impl].push_back(j["one_hop_us"]["p99"]);
      max[impl].push_back(j["one_hop_us"]["max"]);
      data_sharing = data_sharing || j["data_sharing"].get<bool>();
      rounds.push_back(j);
    }
  }
  json out;
  out["rounds"] = rounds;
  if (!o.security_dir.empty()) {
    out["secured"] = {{"p50_us", Median(p50["secured"])},
                      {"p99_us", Median(p99["secured"])},
                      {"max_us", *std::max_element(max["secured"].begin(), max["secured"].end())}};
    out["secured_over_shipland_p50"] = Median(p50["secured"]) / Median(p50["shipland"]);
    out["secured_over_shipland_p99"] = Median(p99["secured"]) / Median(p99["shipland"]);
  }
  for (const char* impl : {"shipland", "bare"}) {
    out[impl] = {{"p50_us", Median(p50[impl])},
                 {"p99_us", Median(p99[impl])},
                 {"max_us", *std::max_element(max[impl].begin(), max[impl].end())}};
  }
  out["ratio_p50"] = Median(p50["shipland"]) / Median(p50["bare"]);
  out["ratio_p99"] = Median(p99["shipland"]) / Median(p99["bare"]);
  const std::string xml = ReadFile(o.qos);
  out["transport"] = data_sharing                                        ? "data-sharing"
                     : xml.find("<type>SHM</type>") != std::string::npos ? "shared memory"
                                                                         : "UDP";
  return out;
}

// (b) Lockstep: the four-process loop against the single-process simulator.
// security: --security DIR --security-mode M for the launch, or nothing.
json BenchLockstep(const std::string& scenario, const std::filesystem::path& dir, ProcessSet& procs,
                   const std::vector<std::string>& security) {
  const std::string shipland = resources::ExecutableDir() + "/shipland";
  spdlog::info("bench: shipland sim {}", scenario);
  if (!Succeeded(RunToEnd(procs, "sim",
                          {shipland, "--log-level", "warn", "sim", scenario, "--out",
                           (dir / "sim").string(), "--no-progress"},
                          (dir / "sim.log").string(), 600.0))) {
    throw std::runtime_error("shipland sim failed: see " + (dir / "sim.log").string());
  }
  spdlog::info("bench: shipland launch {} (lockstep)", scenario);
  if (!Succeeded(RunToEnd(procs, "launch",
                          With({shipland, "launch", scenario, "--mode", "lockstep", "--out",
                                (dir / "lockstep").string(), "--no-progress", "--no-plot"},
                               security),
                          (dir / "lockstep.log").string(), 1800.0))) {
    throw std::runtime_error("the lockstep launch failed: see " + (dir / "lockstep.log").string());
  }
  const json sim = json::parse(ReadFile((dir / "sim" / "summary.json").string()));
  const double steps = sim["steps"].get<double>();
  const double sim_rate = steps / sim["wall_time_s"].get<double>();
  std::map<std::int64_t, recording::Timing> times;
  recording::RecordingReader((dir / "lockstep" / "recording.sqlite").string())
      .Samples<msg::ControlCommand>(&times);
  if (times.size() < 2) throw std::runtime_error("the lockstep recording has no commands");
  std::int64_t first = INT64_MAX, last = INT64_MIN;
  for (const auto& [seq, t] : times) {
    first = std::min(first, t.publish_steady_ns);
    last = std::max(last, t.publish_steady_ns);
  }
  const double span_s = static_cast<double>(last - first) / 1e9;
  const double loop_rate = static_cast<double>(times.size() - 1) / span_s;
  const json whole = json::parse(ReadFile((dir / "lockstep" / "summary.json").string()));
  return {{"steps", steps},
          {"distributed_steps_per_s", loop_rate},
          {"distributed_with_startup_steps_per_s", steps / whole["wall_time_s"].get<double>()},
          {"sim_steps_per_s", sim_rate},
          {"sim_over_distributed", sim_rate / loop_rate}};
}

// CPU use of one component over the status rows whose publish time lies in [from, to].
std::optional<double> CpuPercent(const std::vector<std::pair<std::int64_t, double>>& rows,
                                 std::int64_t from, std::int64_t to) {
  const std::pair<std::int64_t, double>* first = nullptr;
  const std::pair<std::int64_t, double>* last = nullptr;
  for (const auto& r : rows) {
    if (r.first < from || r.first > to) continue;
    if (first == nullptr) first = &r;
    last = &r;
  }
  if (first == nullptr || first == last) return std::nullopt;
  return 100.0 * (last->second - first->second) /
         (static_cast<double>(last->first - first->first) / 1e9);
}

// The plant's state->command latency, from the figures of its final ComponentStatus.
json EndToEnd(const std::vector<recording::StatusRow>& statuses) {
  const recording::StatusRow* plant_final = nullptr;
  for (const auto& s : statuses) {
    if (s.component == sim::topology::kQuadrotorPlant && s.figures.count("state_to_command_p50_us"))
      plant_final = &s;
  }
  if (plant_final == nullptr) {
    throw std::runtime_error("the recording has no state->command latency of the plant");
  }
  const auto& fig = plant_final->figures;
  return {{"commands", static_cast<std::int64_t>(fig.at("state_to_command_commands"))},
          {"p50_us", fig.at("state_to_command_p50_us")},
          {"p99_us", fig.at("state_to_command_p99_us")},
          {"max_us", fig.at("state_to_command_max_us")}};
}

// (c) Realtime, with the monitor attached for the second half.
json BenchRealtime(const std::string& scenario, double horizon_s, int domain,
                   const std::filesystem::path& dir, ProcessSet& procs,
                   const std::vector<std::string>& security) {
  const std::string shipland = resources::ExecutableDir() + "/shipland";
  const auto run = dir / "realtime";
  spdlog::info("bench: shipland launch {} (realtime, {:.0f} s; the monitor joins halfway)",
               scenario, horizon_s);
  Child& launch = procs.Start(
      "launch",
      With({shipland, "launch", scenario, "--mode", "realtime", "--domain", std::to_string(domain),
            "--out", run.string(), "--no-progress", "--no-plot"},
           security),
      (dir / "realtime.log").string());
  // The loop runs once the controller reports running (through its ComponentStatus).
  monitor::Monitor watch(domain, dds::DefaultQosFile(), sim::topology::RoleNames());
  auto controller_running = [&] {
    for (const auto& c : watch.Take().components) {
      if (c.name == sim::topology::kLandingController && c.state == monitor::State::kRunning)
        return true;
    }
    return false;
  };
  auto wait_until = [&](auto done, double timeout_s) {
    const auto by = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (!done() && !launch.exited && Clock::now() < by) {
      procs.Poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  };
  wait_until(controller_running, 60.0);
  if (launch.exited || !controller_running()) {
    throw std::runtime_error("the realtime launch did not start: see " +
                             (dir / "realtime.log").string());
  }
  const auto loop_start = Clock::now();
  wait_until(
      [&] { return Clock::now() - loop_start > std::chrono::duration<double>(horizon_s / 2); },
      horizon_s);
  const std::int64_t attach_ns = dds::SystemNowNs();
  Child& mon = procs.Start(
      "monitor",
      With({shipland, "monitor", "--domain", std::to_string(domain), "--json"}, security),
      (dir / "monitor.jsonl").string());
  wait_until([] { return false; }, horizon_s + 60.0);
  procs.Stop(mon, std::chrono::milliseconds(3000));
  if (!launch.exited) {
    procs.Stop(launch, std::chrono::milliseconds(5000));
    throw std::runtime_error("the realtime launch did not end: see " +
                             (dir / "realtime.log").string());
  }
  if (!Succeeded(launch.status)) {
    throw std::runtime_error("the realtime launch failed: see " + (dir / "realtime.log").string());
  }

  json out;
  const auto statuses =
      recording::RecordingReader((run / "recording.sqlite").string()).ComponentStatuses();
  out["end_to_end"] = EndToEnd(statuses);
  struct Input {
    dds::LatencyCounts counts{};
    double max_us = 0;
    std::uint64_t deadline_missed = 0, received = 0;
  };
  std::map<std::pair<std::string, std::string>, Input> inputs;              // (topic, consumer)
  std::map<std::string, std::vector<std::pair<std::int64_t, double>>> cpu;  // while running
  std::map<std::string, std::int64_t> offered;
  for (const auto& s : statuses) {
    const std::string& comp = s.component;
    if (comp == sim::topology::kRecorder) continue;
    if (s.state == "running") cpu[comp].emplace_back(s.publish_system_ns, s.cpu_time_s);
    offered[comp] = std::max<std::int64_t>(offered[comp], s.offered_deadline_missed);
    for (const auto& i : s.inputs) {
      Input& in = inputs[{i["topic"].get<std::string>(), comp}];
      const auto& h = i["latency_hist"];
      for (int b = 0; b < dds::kLatencyBuckets && b < static_cast<int>(h.size()); ++b) {
        in.counts[b] += h[b].get<std::uint32_t>();
      }
      in.max_us = std::max(in.max_us, i["latency_max_us"].get<double>());
      in.deadline_missed = std::max(in.deadline_missed, i["deadline_missed"].get<std::uint64_t>());
      in.received = std::max(in.received, i["received"].get<std::uint64_t>());
    }
  }
  out["inputs"] = json::array();
  std::uint64_t misses = 0;
  for (const auto& [key, in] : inputs) {
    misses += in.deadline_missed;
    out["inputs"].push_back({{"topic", key.first},
                             {"consumer", key.second},
                             {"received", in.received},
                             {"deadline_missed", in.deadline_missed},
                             {"latency_p50_us", dds::LatencyQuantileUs(in.counts, 0.5, in.max_us)},
                             {"latency_p99_us", dds::LatencyQuantileUs(in.counts, 0.99, in.max_us)},
                             {"latency_max_us", in.max_us}});
  }
  out["deadline_missed_total"] = misses;
  out["components"] = json::array();
  for (const auto& [comp, rows] : cpu) {
    if (rows.empty()) continue;
    const std::int64_t second = 1000000000;
    const auto before = CpuPercent(rows, rows.front().first + second, attach_ns);
    const auto after = CpuPercent(rows, attach_ns + 2 * second, rows.back().first);
    json c = {{"name", comp}, {"offered_deadline_missed", offered[comp]}};
    c["cpu_percent_without_monitor"] = before ? json(*before) : json(nullptr);
    c["cpu_percent_with_monitor"] = after ? json(*after) : json(nullptr);
    c["monitor_overhead"] =
        before && after && *before > 0 ? json(*after / *before - 1.0) : json(nullptr);
    out["components"].push_back(c);
  }
  // What the monitor saw, as a check that it was attached.
  std::set<std::string> seen;
  std::ifstream mj((dir / "monitor.jsonl").string());
  std::string l;
  while (std::getline(mj, l)) {
    if (l.empty() || l[0] != '{') continue;
    const json snapshot = json::parse(l);
    for (const auto& c : snapshot["components"]) {
      if (c["state"] == "running") seen.insert(c["name"].get<std::string>());
    }
  }
  out["monitor_saw_running"] = seen;
  out["horizon_s"] = horizon_s;
  return out;
}

std::string Verdict(double value, double target) {
  if (value <= target) return "met";
  return fmt::format("missed by {:.0f}%", 100.0 * (value / target - 1.0));
}

void PrintTable(const json& r) {
  std::ostringstream o;
  o << "\nshipland bench (" << r["scenario"].get<std::string>() << ")\n";
  if (r.contains("pingpong")) {
    const json& p = r["pingpong"];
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
  if (r.contains("lockstep")) {
    const json& l = r["lockstep"];
    o << fmt::format(
        "lockstep, {:.0f} steps: distributed loop {:.0f} steps/s (with start-up {:.0f}); "
        "shipland sim {:.0f} steps/s; sim / distributed {:.0f}x\n",
        l["steps"].get<double>(), l["distributed_steps_per_s"].get<double>(),
        l["distributed_with_startup_steps_per_s"].get<double>(), l["sim_steps_per_s"].get<double>(),
        l["sim_over_distributed"].get<double>());
  }
  if (r.contains("realtime")) {
    const json& t = r["realtime"];
    const json& e = t["end_to_end"];
    o << fmt::format(
        "realtime, {:.0f} s: QuadrotorState publish -> command at the plant over {} commands:\n"
        "  p50 {:.1f} us (target < 100: {}), p99 {:.1f} us (target < 500: {}), max {:.1f} us\n",
        t["horizon_s"].get<double>(), e["commands"].get<std::int64_t>(), e["p50_us"].get<double>(),
        Verdict(e["p50_us"].get<double>(), 100.0), e["p99_us"].get<double>(),
        Verdict(e["p99_us"].get<double>(), 500.0), e["max_us"].get<double>());
    o << fmt::format("  {:30s} {:22s} {:>9s} {:>9s} {:>10s} {:>10s} {:>10s}\n", "TOPIC", "CONSUMER",
                     "RECEIVED", "DEADLINE", "p50 us", "p99 us", "max us");
    for (const auto& i : t["inputs"]) {
      o << fmt::format("  {:30s} {:22s} {:>9} {:>9} {:>10.1f} {:>10.1f} {:>10.1f}\n",
                       i["topic"].get<std::string>(), i["consumer"].get<std::string>(),
                       i["received"].get<std::uint64_t>(),
                       i["deadline_missed"].get<std::uint64_t>(), i["latency_p50_us"].get<double>(),
                       i["latency_p99_us"].get<double>(), i["latency_max_us"].get<double>());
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
  if (r["security"] != "none") {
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
      for (const auto& c : a["components"])
        cpu[c["name"]].second = c["cpu_percent_without_monitor"];
      for (const auto& [name, v] : cpu) {
        auto num = [](const json& x) {
          return x.is_null() ? std::string("-") : fmt::format("{:.1f}", x.get<double>());
        };
        o << fmt::format("  CPU % of a core, {:22s} {:>8s} secured, {:>8s} unsecured\n", name,
                         num(v.second), num(v.first));
      }
    }
  }
  std::cout << o.str() << std::flush;
}

int RunBench(const BenchOptions& o) {
  setenv("SKIP_DEFAULT_XML_FILE", "1", 1);
  const std::filesystem::path dir(o.out);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir);
  BenchOptions opt = o;
  if (opt.qos.empty()) {
    opt.qos = dds::DefaultQosFile();
  } else {
    setenv("SHIPLAND_QOS_FILE", opt.qos.c_str(), 1);  // every process of the bench uses it
  }
  if (!opt.security_dir.empty()) {
    opt.security_dir = std::filesystem::absolute(opt.security_dir).string();
    if (opt.security_mode.empty()) opt.security_mode = "encrypt";
    // Refused credentials end the bench before anything runs; the bench's own participant
    // watches ComponentStatus as the monitor does (secured while it measures a secured part).
    if (!EnableSecurity(opt.security_dir, opt.security_mode, sim::topology::kMonitorTool)) return 2;
    dds::SetParticipantProperties({});
  }
  // The bench's own participant (the realtime part's monitor) is secured while a secured part
  // runs; the processes it starts get these arguments.
  const std::vector<std::string> security = {"--security", opt.security_dir, "--security-mode",
                                             opt.security_mode};
  const auto secure = [&](bool on) {
    if (on) {
      EnableSecurity(opt.security_dir, opt.security_mode, sim::topology::kMonitorTool);
    } else {
      dds::SetParticipantProperties({});
    }
  };
  const std::set<std::string> parts(o.parts.begin(), o.parts.end());
  json result;
  result["scenario"] = o.scenario;
  result["qos_file"] = opt.qos;
  result["security"] = opt.security_dir.empty() ? std::string("none") : opt.security_mode;
  int lock_fd = -1;
  ProcessSet procs;
  try {
    std::string scenario = o.scenario;
    if (o.horizon_s) scenario = ScenarioWithHorizon(o.scenario, *o.horizon_s, dir);
    const double horizon = YAML::LoadFile(scenario)["simulation"]["horizon_s"].as<double>();
    const int domain = ClaimFreeDomain(&lock_fd);
    if (parts.count("pingpong")) {
      std::filesystem::create_directories(dir / "pingpong");
      result["pingpong"] = BenchPingPong(opt, domain, dir / "pingpong", procs);
    }
    const bool secured = !opt.security_dir.empty();
    if (parts.count("lockstep")) {
      result["lockstep"] = BenchLockstep(scenario, dir, procs, {});
      if (secured) {
        secure(true);
        std::filesystem::create_directories(dir / "secured");
        result["lockstep_secured"] = BenchLockstep(scenario, dir / "secured", procs, security);
        secure(false);
      }
    }
    if (parts.count("realtime")) {
      result["realtime"] = BenchRealtime(scenario, horizon, domain, dir, procs, {});
      if (secured) {
        secure(true);
        std::filesystem::create_directories(dir / "secured");
        result["realtime_secured"] =
            BenchRealtime(scenario, horizon, domain, dir / "secured", procs, security);
        secure(false);
      }
    }
  } catch (const std::exception& e) {
    spdlog::error("bench: {}", e.what());
    return 1;
  }
  std::ofstream((dir / "bench.json").string())
      << result.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  PrintTable(result);
  spdlog::info("wrote {}", (dir / "bench.json").string());
  return 0;
}

}  // namespace

Action AddBenchCommand(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* sub = app.add_subcommand(
      "bench",
      "Measure the distributed system: one DDS hop (shipland against bare Fast DDS, same QoS), "
      "the lockstep loop against `shipland sim`, and a realtime run's end-to-end latency, "
      "deadline misses and CPU use with and without the monitor; prints a table and writes "
      "DIR/bench.json (several minutes on the paper's scenario)");
  sub->add_option("scenario", o->scenario, "scenario file")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "output directory (replaced)")->capture_default_str();
  sub->add_option("--only", o->parts, "the parts to run")
      ->check(CLI::IsMember({"pingpong", "lockstep", "realtime"}))
      ->delimiter(',');
  sub->add_option("--pings", o->pings, "round trips per ping-pong round")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--rounds", o->rounds, "ping-pong rounds per implementation")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--horizon", o->horizon_s,
                  "run the lockstep and realtime parts over this many seconds instead of the "
                  "scenario's horizon")
      ->check(CLI::PositiveNumber);
  sub->add_option("--qos", o->qos,
                  "Fast DDS XML QoS file for every process of the bench (default: the project's)")
      ->check(CLI::ExistingFile);
  AddSecurityOptions(*sub, &o->security_dir, &o->security_mode,
                     "every process of the bench joins with its identity (the ping-pong as "
                     "bench, the runs as a secured launch), to compare with the bench without it");
  return [o] { return RunBench(*o); };
}

}  // namespace shipland::tools
