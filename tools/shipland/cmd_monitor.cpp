// `shipland monitor`: a live view of a running system on a domain.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <csignal>
#include <iostream>
#include <thread>

#include "shipland/sim/topology.hpp"

#include "commands.hpp"
#include "shipland/dds/fastdds_log.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/launch/process.hpp"
#include "shipland/monitor/monitor.hpp"

namespace shipland::tools {

namespace {

std::atomic<bool> g_stop_monitor{false};
void OnStopMonitor(int) {
  g_stop_monitor.store(true);
}

struct MonitorOptions {
  int domain = -1;  // < 0: the launch running on this machine
  bool json = false;
  bool once = false;
  double window_s = 5.0;
  double duration_s = 0.0;
  int metrics_port = 0;
  std::string metrics_bind = "127.0.0.1";
  std::string qos;  // empty: the project's (or $SHIPLAND_QOS_FILE)
  std::vector<std::string> expect = sim::topology::RoleNames();
};

// Without --domain: the one launch running on this machine (its domain, and its host's
// profiles unless --qos names others). 2 when there is none or more than one.
int ChooseLaunch(MonitorOptions& o) {
  const std::vector<launch::LaunchRecord> running = launch::RunningLaunches();
  if (running.empty()) {
    spdlog::error(
        "no shipland launch is running on this machine: give --domain N to watch a domain "
        "(a launch prints its domain when it starts)");
    return 2;
  }
  if (running.size() > 1) {
    std::string list;
    for (const auto& r : running)
      list += fmt::format("\n  --domain {}: {}", r.domain, r.Describe());
    spdlog::error("{} shipland launches are running on this machine; say which with --domain:{}",
                  running.size(), list);
    return 2;
  }
  const launch::LaunchRecord& r = running.front();
  o.domain = r.domain;
  if (o.qos.empty()) o.qos = r.qos_file;
  spdlog::info("watching domain {}: the launch of {}", r.domain, r.Describe());
  return 0;
}

int RunMonitor(MonitorOptions o) {
  if (o.domain < 0) {
    if (const int rc = ChooseLaunch(o); rc != 0) return rc;
  }
  std::signal(SIGINT, OnStopMonitor);
  std::signal(SIGTERM, OnStopMonitor);
  setenv("SKIP_DEFAULT_XML_FILE", "1", 1);
  try {
    dds::FastDdsLogGuard log_guard;
    monitor::Monitor m(o.domain, o.qos.empty() ? dds::DefaultQosFile() : o.qos, o.expect,
                       o.window_s);
    std::unique_ptr<monitor::MetricsExporter> metrics;
    if (o.metrics_port > 0) {
      metrics = std::make_unique<monitor::MetricsExporter>(o.metrics_bind, o.metrics_port);
      spdlog::info("metrics on http://{}:{}/metrics", o.metrics_bind, o.metrics_port);
    }
    const bool tty = isatty(STDOUT_FILENO) != 0 && !o.json;
    auto show = [&](const monitor::Snapshot& s) {
      if (o.json) {
        std::cout << monitor::ToJson(s).dump(-1, ' ', false,
                                             nlohmann::json::error_handler_t::replace)
                  << std::endl;
      } else {
        if (tty && !o.once) std::cout << "\033[H\033[2J";
        std::cout << monitor::FormatTable(s, o.domain) << std::endl;
      }
    };
    if (o.once) {
      // Two status periods and a half: every live component has reported by then.
      std::this_thread::sleep_for(std::chrono::milliseconds(2500));
      const monitor::Snapshot s = m.Take();
      show(s);
      if (s.any_missing) spdlog::error("a component is missing");
      if (s.any_deadline_missed) spdlog::error("a deadline was missed");
      if (s.scenarios_differ) spdlog::error("the components read different scenario files");
      return s.any_missing || s.any_deadline_missed || s.scenarios_differ ? 1 : 0;
    }
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    while (!g_stop_monitor.load()) {
      next += std::chrono::seconds(1);
      while (!g_stop_monitor.load() && std::chrono::steady_clock::now() < next) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      if (g_stop_monitor.load()) break;
      const monitor::Snapshot snap = m.Take();
      if (metrics) metrics->Update(snap);
      show(snap);
      if (o.duration_s > 0 &&
          std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(o.duration_s)) {
        break;
      }
    }
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

}  // namespace

Action AddMonitorCommand(CLI::App& app) {
  auto o = std::make_shared<MonitorOptions>();
  CLI::App* sub = app.add_subcommand(
      "monitor",
      "Live table of every shipland component and topic on a domain: state, rates, latency, "
      "deadline misses, lost samples");
  sub->add_option("--domain", o->domain,
                  "DDS domain id (default: that of the shipland launch running on this machine)")
      ->check(CLI::Range(0, 232));
  sub->add_flag("--json", o->json, "one JSON object per refresh on stdout");
  sub->add_flag("--once", o->once,
                "print one table after 2.5 s and exit 1 if a component is missing or a deadline "
                "was missed");
  sub->add_option("--window", o->window_s, "sliding window for rates and latency (s)")
      ->capture_default_str()
      ->check(CLI::Range(1.0e-9, 1.0e9));
  sub->add_option("--duration", o->duration_s, "stop after this many seconds (0: until Ctrl-C)")
      ->check(CLI::Range(0.0, 1.0e9));
  sub->add_option("--metrics-port", o->metrics_port,
                  "serve the figures in the Prometheus text format on this port (0: off)")
      ->check(CLI::Range(0, 65535));
  sub->add_option("--metrics-bind", o->metrics_bind, "address the metrics endpoint listens on")
      ->capture_default_str();
  sub->add_option("--qos", o->qos,
                  "Fast DDS XML QoS file; on a deployed host, the fastdds_HOST.xml its launch "
                  "wrote (same transport and discovery)")
      ->check(CLI::ExistingFile);
  sub->add_option("--expect", o->expect, "components that must be there")->capture_default_str();
  auto sec = std::make_shared<std::pair<std::string, std::string>>();
  AddSecurityOptions(*sub, &sec->first, &sec->second,
                     "it joins as the monitor (may read ComponentStatus, nothing else)");
  return [o, sec] {
    if (!EnableSecurity(sec->first, sec->second, sim::topology::kMonitorTool)) return 2;
    return RunMonitor(*o);
  };
}

}  // namespace shipland::tools
