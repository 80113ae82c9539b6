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
#include "bench_table.hpp"
#include "bench_util.hpp"
#include "commands.hpp"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/fastdds_log.hpp"
#include "shipland/dds/latency_histogram.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/launch/process.hpp"
#include "shipland/monitor/monitor.hpp"
#include "shipland/monitor/run_figures.hpp"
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
  std::vector<std::string> waits;  // lockstep again with each: loop, listener, spin:N
  std::string qos;
  std::string security_dir, security_mode;  // DDS Security for every process of the bench
};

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
                           (dir / "sim").string(), "--no-progress", "--no-csv"},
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
  return {
      {"steps", steps},
      {"distributed_steps_per_s", loop_rate},
      {"distributed_with_startup_steps_per_s", steps / whole["wall_time_s"].get<double>()},
      {"sim_steps_per_s", sim_rate},
      {"sim_over_distributed", sim_rate / loop_rate},
      {"critical_path", LockstepCriticalPath((dir / "lockstep" / "recording.sqlite").string())}};
}

// (b') The lockstep loop again with each way of waiting for an input (timing.step_on,
// timing.spin_us), the options side by side in one run.
json BenchWaits(const BenchOptions& o, const std::string& scenario,
                const std::filesystem::path& dir, ProcessSet& procs) {
  json out = json::array();
  for (const std::string& wait : o.waits) {
    std::string name = wait;
    std::replace(name.begin(), name.end(), ':', '_');
    const auto d = dir / ("wait_" + name);
    std::filesystem::create_directories(d);
    const json l = BenchLockstep(ScenarioWithWait(scenario, wait, d), d, procs, {});
    out.push_back({{"wait", wait},
                   {"distributed_steps_per_s", l["distributed_steps_per_s"]},
                   {"critical_path", l["critical_path"]}});
  }
  return out;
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

  const auto statuses =
      Recorded(recording::RecordingReader((run / "recording.sqlite").string()).ComponentStatuses());
  json out = monitor::RunFigures(statuses, attach_ns);
  out["end_to_end"] = monitor::EndToEnd(statuses);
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
      if (!o.waits.empty()) result["lockstep_waits"] = BenchWaits(o, scenario, dir, procs);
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
  PrintBenchTable(result);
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
  sub->add_option("--waits", o->waits,
                  "run the lockstep part again with each way a component waits for its inputs: "
                  "listener (steps on the middleware's thread), loop (its own thread, woken), "
                  "spin:N (its own, spinning N us first), e.g. loop,listener,spin:50")
      ->delimiter(',')
      ->check([](const std::string& w) {
        if (w == "loop" || w == "listener") return std::string();
        if (w.rfind("spin:", 0) == 0) {
          try {
            const double us = std::stod(w.substr(5));
            if (us >= 0 && us <= 10000) return std::string();
          } catch (const std::exception&) {
          }
        }
        return "'" + w + "' is not loop, listener or spin:N (N from 0 to 10000 us)";
      });
  sub->add_option("--qos", o->qos,
                  "Fast DDS XML QoS file for every process of the bench (default: the project's)")
      ->check(CLI::ExistingFile);
  AddSecurityOptions(*sub, &o->security_dir, &o->security_mode,
                     "every process of the bench joins with its identity (the ping-pong as "
                     "bench, the runs as a secured launch), to compare with the bench without it");
  return [o] { return RunBench(*o); };
}

}  // namespace shipland::tools
