// `shipland launch`: the four component processes and the recorder on this machine, on a free
// DDS domain; then trajectory.csv, summary.json and the figures from the recording.
#include <fcntl.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <thread>

#include "ShiplandTypesPubSubTypes.h"
#include "commands.hpp"
#include "process.hpp"
#include "progress.hpp"
#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/fastdds_log.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/topics.hpp"
#include "shipland/monitor/monitor.hpp"
#include "shipland/recording/recording.hpp"

namespace shipland::tools {

namespace {

namespace topics = shipland::dds::topics;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_interrupted{false};
void OnInterrupt(int) {
  g_interrupted.store(true);
}

const char* const kComponents[] = {"vessel_motion", "quadrotor_plant", "disturbance_observer",
                                   "landing_controller"};

struct LaunchOptions {
  std::string scenario;
  std::string out = "out/launch";
  std::string mode;
  int domain = -1;
  bool plot = true;
  bool progress = true;
  std::string log_level = "info";
  double status_timeout_s = 3.0;
  // Vessel replay (passed to vessel_motion only).
  std::string vessel_replay;
  std::optional<double> rate, start_s, end_s;
  bool loop = false;
};

int RunLaunch(const LaunchOptions& o) {
  config::ScenarioConfig cfg;
  try {
    cfg = config::LoadScenarioFile(o.scenario);
    if (!o.mode.empty()) cfg.timing.mode = config::ParseTimingMode(o.mode);
  } catch (const config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  const std::string mode = config::ToString(cfg.timing.mode);
  const std::int64_t steps = cfg.scenario.ControlSteps();
  const double horizon = static_cast<double>(steps) * cfg.scenario.sim.control_dt_s;

  int lock_fd = -1;
  int domain = o.domain;
  try {
    if (domain < 0) domain = ClaimFreeDomain(&lock_fd);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  const std::filesystem::path out(o.out);
  std::filesystem::create_directories(out / "logs");
  const std::string recording = (out / "recording.sqlite").string();
  const std::string bin = ExecutableDir();
  setenv("SKIP_DEFAULT_XML_FILE", "1", 1);  // a stray DEFAULT_FASTRTPS_PROFILES.xml changes nothing

  struct sigaction sa {};
  sa.sa_handler = OnInterrupt;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  spdlog::info("launching {} in {} mode on domain {}: {} s in {} steps; logs in {}", o.scenario,
               mode, domain, horizon, steps, (out / "logs").string());
  const auto start = Clock::now();
  ProcessSet procs;
  int failures = 0;
  try {
    dds::FastDdsLogGuard log_guard;
    dds::Participant participant(domain, dds::DefaultQosFile(), topics::kParticipantProfile);
    dds::Reader<msg::LandingStatusPubSubType> landing(participant, topics::kLandingStatus,
                                                      topics::StepReaderProfile(mode));
    std::mutex status_mutex;
    std::map<std::string, Clock::time_point> last_status;
    std::map<std::string, msg::ComponentState> last_state;
    dds::Reader<msg::ComponentStatusPubSubType> status(
        participant, topics::kComponentStatus, topics::kStatusReaderProfile,
        [&](const dds::Received<msg::ComponentStatus>& r) {
          std::lock_guard<std::mutex> lock(status_mutex);
          last_status[r.sample.component_name().to_string()] = Clock::now();
          last_state[r.sample.component_name().to_string()] = r.sample.state();
        });

    const std::vector<std::string> common = {
        "--config", o.scenario,    "--domain",  std::to_string(domain), "--mode",
        mode,       "--log-level", o.log_level, "--with-recorder"};
    // The recorder first, so that it is subscribed before the first sample.
    std::vector<std::string> rec = {
        bin + "/shipland", "--log-level",          o.log_level, "record", "--config", o.scenario,
        "--domain",        std::to_string(domain), "--mode",    mode,     "--out",    recording};
    Child& recorder = procs.Start("recorder", rec, (out / "logs" / "recorder.log").string());
    const auto ready_by = Clock::now() + std::chrono::seconds(10);
    while (!LogContains(recorder.log_path, "recording domain") && Clock::now() < ready_by &&
           procs.Poll().empty()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (recorder.exited || !LogContains(recorder.log_path, "recording domain")) {
      spdlog::error("the recorder did not start (see {})", recorder.log_path);
      return 1;
    }
    for (const char* name : kComponents) {
      std::vector<std::string> argv = {bin + "/" + name};
      argv.insert(argv.end(), common.begin(), common.end());
      if (std::string(name) == "vessel_motion") {
        if (!o.vessel_replay.empty()) {
          argv.insert(argv.end(),
                      {"--replay", std::filesystem::absolute(o.vessel_replay).string()});
        }
        if (o.rate) argv.insert(argv.end(), {"--rate", fmt::format("{}", *o.rate)});
        if (o.start_s) argv.insert(argv.end(), {"--start", fmt::format("{}", *o.start_s)});
        if (o.end_s) argv.insert(argv.end(), {"--end", fmt::format("{}", *o.end_s)});
        if (o.loop) argv.insert(argv.end(), {"--at-end", "loop"});
      }
      procs.Start(name, argv, (out / "logs" / (std::string(name) + ".log")).string());
    }

    // Metrics for dashboards, when the scenario asks for them (monitoring.metrics_port).
    std::unique_ptr<monitor::Monitor> watch;
    std::unique_ptr<monitor::MetricsExporter> metrics;
    if (cfg.monitoring.metrics_port > 0) {
      watch = std::make_unique<monitor::Monitor>(
          domain, dds::DefaultQosFile(),
          std::vector<std::string>(std::begin(kComponents), std::end(kComponents)));
      metrics = std::make_unique<monitor::MetricsExporter>(cfg.monitoring.metrics_bind,
                                                           cfg.monitoring.metrics_port);
      spdlog::info("metrics on http://{}:{}/metrics", cfg.monitoring.metrics_bind,
                   cfg.monitoring.metrics_port);
    }
    auto next_metrics = Clock::now();
    Progress progress("launch", steps, o.progress);
    const auto status_timeout = std::chrono::duration<double>(o.status_timeout_s);
    const auto startup_timeout =
        std::chrono::duration<double>(cfg.timing.startup_timeout_s + o.status_timeout_s);
    int components_done = 0;
    while (components_done < 4) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (g_interrupted.load()) {
        spdlog::warn("interrupted: stopping every component");
        procs.StopAll(std::chrono::milliseconds(3000));
        return 130;
      }
      for (Child* c : procs.Poll()) {
        const bool ok = WIFEXITED(c->status) && WEXITSTATUS(c->status) == 0;
        if (c->name == "recorder") {
          if (!ok) {
            spdlog::error("recorder {} (see {})", DescribeExit(c->status), c->log_path);
            ++failures;
          }
          continue;
        }
        if (ok) {
          ++components_done;
          continue;
        }
        spdlog::error("{} {} (see {})", c->name, DescribeExit(c->status), c->log_path);
        ++failures;
      }
      if (failures > 0) break;
      // A live component whose ComponentStatus went quiet has stopped working.
      const auto now = Clock::now();
      {
        std::lock_guard<std::mutex> lock(status_mutex);
        for (auto& c : procs.children()) {
          if (c.exited || c.name == "recorder") continue;
          const auto it = last_status.find(c.name);
          if (it == last_status.end()) {
            if (now - start > startup_timeout) {
              spdlog::error("{} never published ComponentStatus within {:.0f} s", c.name,
                            startup_timeout.count());
              ++failures;
            }
          } else if (now - it->second > status_timeout && last_state[c.name] != msg::STOPPED) {
            spdlog::error("{} stopped publishing ComponentStatus ({:.1f} s since the last)", c.name,
                          std::chrono::duration<double>(now - it->second).count());
            ++failures;
          }
        }
      }
      if (failures > 0) break;
      if (metrics && Clock::now() >= next_metrics) {
        next_metrics += std::chrono::seconds(1);
        metrics->Update(watch->Take());
      }
      if (const auto l = landing.mailbox().Latest()) {
        progress.Update(static_cast<std::int64_t>(l->sample.stamp().seq()));
      }
    }
    if (failures > 0) {
      procs.StopAll(std::chrono::milliseconds(3000));
      spdlog::error("launch failed: {} problem(s); every process is stopped", failures);
      return 1;
    }
    progress.Finish();
    // The components are done; the recorder ends by itself once it has the last step.
    const auto rec_by = Clock::now() + std::chrono::seconds(15);
    while (!recorder.exited && Clock::now() < rec_by) {
      for (Child* c : procs.Poll()) {
        if (!(WIFEXITED(c->status) && WEXITSTATUS(c->status) == 0)) {
          spdlog::error("recorder {} (see {})", DescribeExit(c->status), c->log_path);
          return 1;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!recorder.exited) {
      spdlog::warn("the recorder had not seen the last step after 15 s: stopping it");
      procs.Stop(recorder, std::chrono::milliseconds(5000));
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    procs.StopAll(std::chrono::milliseconds(3000));
    return 1;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  try {
    const auto counts = recording::CountSamples(recording);
    std::string line;
    for (const auto& [table, n] : counts) line += fmt::format(" {}={}", table, n);
    spdlog::info("recording {}:{}", recording, line);
    const auto r = recording::Export(recording, out.string(), false, wall);
    spdlog::info("run took {:.2f} s ({:.0f} steps/s); wrote {} rows to {}", wall,
                 static_cast<double>(steps + 1) / wall, r.rows, (out / "trajectory.csv").string());
    spdlog::info("final e1 = [{:.4g} m, {:.4g}, {:.4g}, {:.4g} rad]", r.summary.e1_final[0],
                 r.summary.e1_final[1], r.summary.e1_final[2], r.summary.e1_final[3]);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  if (o.plot && Plot(out.string()) != 0) return 1;
  if (lock_fd >= 0) close(lock_fd);
  return 0;
}

}  // namespace

Action AddLaunchCommand(CLI::App& app) {
  auto o = std::make_shared<LaunchOptions>();
  CLI::App* sub = app.add_subcommand(
      "launch",
      "Run a scenario as the four DDS component processes plus the recorder on this machine; "
      "writes DIR/recording.sqlite, DIR/trajectory.csv, DIR/summary.json, the figures and "
      "DIR/logs/");
  sub->add_option("scenario", o->scenario, "scenario file, e.g. configs/paper.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "output directory")->capture_default_str();
  sub->add_option("--mode", o->mode, "override the scenario's timing.mode")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  sub->add_option("--domain", o->domain, "DDS domain id (default: a free one)")
      ->check(CLI::Range(0, 232));
  sub->add_option("--log-level", o->log_level, "log level of the components")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  sub->add_option("--status-timeout", o->status_timeout_s,
                  "seconds without ComponentStatus after which a live component counts as "
                  "stopped")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--vessel-replay", o->vessel_replay,
                  "replay this shipland recording (.sqlite) or CSV motion log as the vessel's "
                  "motion (overrides vessel.source)")
      ->check(CLI::ExistingFile);
  sub->add_option("--rate", o->rate,
                  "realtime replay: stream seconds per run second (0.5, 2, ...; 0 = as fast as "
                  "possible)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--start", o->start_s, "replay: stream time at run time 0 (s)");
  sub->add_option("--end", o->end_s, "replay: stream time where the stream ends (s)");
  sub->add_flag("--loop", o->loop, "replay: start the stream again at its end");
  sub->add_flag("!--no-plot", o->plot, "do not write the figures");
  sub->add_flag("!--no-progress", o->progress, "do not show progress on stderr");
  return [o] { return RunLaunch(*o); };
}

}  // namespace shipland::tools
