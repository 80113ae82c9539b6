// `shipland launch`: a thin command over the launch library. It makes the plan (what runs
// where, launch/plan.hpp), claims a domain and writes this host's profiles, lets the supervisor
// run it (launch/supervisor.hpp), and then, as a separate step on the host with the recorder,
// exports trajectory.csv, summary.json and the figures from the recording.
#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "shipland/dds/fastdds_log.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/io/summary_json.hpp"
#include "shipland/launch/deploy_profiles.hpp"
#include "shipland/launch/plan.hpp"
#include "shipland/launch/process.hpp"
#include "shipland/launch/supervisor.hpp"
#include "shipland/recording/fault_report.hpp"
#include "shipland/recording/reader.hpp"
#include "shipland/recording/recording.hpp"
#include "shipland/resources/resources.hpp"
#include "shipland/security/security.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::tools {

namespace {

using Clock = std::chrono::steady_clock;

std::atomic<bool> g_interrupted{false};
void OnInterrupt(int) {
  g_interrupted.store(true);
}

struct Display {
  bool plot = true;
  bool progress = true;
};

// The project's QoS asks for a 4 MiB socket receive buffer for the recorder
// (configs/qos/shipland_qos.xml says why); the kernel gives at most net.core.rmem_max.
void WarnSmallSocketBuffers() {
  constexpr long kAsked = 4194304;
  for (const char* limit : {"rmem_max"}) {
    std::ifstream in(std::string("/proc/sys/net/core/") + limit);
    long bytes = 0;
    if (!(in >> bytes) || bytes >= kAsked) continue;
    spdlog::warn(
        "net.core.{} is {} bytes, below the {} the QoS asks for the recorder's socket: a "
        "recorder starved of CPU for a moment can lose samples; raise it with "
        "`sysctl -w net.core.{}={}` (as root)",
        limit, bytes, kAsked, limit, kAsked);
  }
}

// The rejoins of the report with the bound they are held to: a rejoining process takes no state
// more than two standby.state_period_s behind its inputs, and answers within a deadline after.
nlohmann::json RejoinsWithBound(const config::ScenarioConfig& c, nlohmann::json rejoins) {
  const double dt = c.scenario.sim.control_dt_s;
  const auto bound = 2 * std::max<std::int64_t>(1, std::llround(c.standby.state_period_s / dt)) +
                     std::llround(c.FailoverS() / dt);
  for (auto& r : rejoins) {
    r["bound_steps"] = bound;
    r["within_bound"] = r["rejoin_steps"].get<std::int64_t>() <= bound;
  }
  return rejoins;
}

// After the run, on the host with the recorder: trajectory.csv, summary.json and the figures.
int ExportRun(const launch::Plan& plan, const Display& show, double wall) {
  bool failed = false;  // the run went non-finite: figures still written, exit 1
  try {
    const auto counts = recording::CountSamples(plan.recording);
    std::string line;
    for (const auto& [table, n] : counts) line += fmt::format(" {}={}", table, n);
    spdlog::info("recording {}:{}", plan.recording, line);
    const auto r = recording::Export(plan.recording, plan.out, false, wall);
    spdlog::info("run took {:.2f} s ({:.0f} steps/s); wrote {} rows to {}", wall,
                 static_cast<double>(plan.steps + 1) / wall, r.rows,
                 (std::filesystem::path(plan.out) / "trajectory.csv").string());
    const sim::Scenario& scenario = plan.scenario.scenario;
    const bool landing = scenario.gear.on || scenario.landing.on;
    if (!landing) {
      spdlog::info("final e1 = [{:.4g} m, {:.4g}, {:.4g}, {:.4g} rad]", r.summary.e1_final[0],
                   r.summary.e1_final[1], r.summary.e1_final[2], r.summary.e1_final[3]);
    }
    bool warning = false;
    for (const auto& line : recording::ExportReport(r, &warning)) {
      spdlog::log(warning ? spdlog::level::warn : spdlog::level::info, "{}", line);
    }
    if (!r.summary.finite) failed = true;
    // The faults and refusals of the run, into summary.json and for people.
    const nlohmann::json report = recording::FaultReport(plan.recording);
    const std::string summary_path = (std::filesystem::path(plan.out) / "summary.json").string();
    nlohmann::json summary;
    {
      std::ifstream in(summary_path);
      summary = nlohmann::json::parse(in);
    }
    summary["faults"] = report["faults"];
    summary["refused"] = report["refused"];
    summary["vessel_lead_s"] = report["vessel_lead_s"];
    summary["failovers"] = report["failovers"];
    summary["rejoins"] = RejoinsWithBound(plan.scenario, report["rejoins"]);
    if (landing) {
      std::vector<std::string> unmatched;
      summary["landing"] = io::LandingToJson(
          scenario, recording::FirstTouchdown(plan.recording, &unmatched), r.summary);
      for (const auto& u : unmatched) spdlog::warn("recording: {}", u);
      if (!unmatched.empty()) summary["landing"]["unmatched_touchdowns"] = unmatched;
      spdlog::log(
          summary["landing"]["landed"].get<bool>() ? spdlog::level::info : spdlog::level::warn,
          "{}", io::LandingLine(summary["landing"]));
    }
    std::ofstream(summary_path) << summary.dump(2, ' ', false,
                                                nlohmann::json::error_handler_t::replace)
                                << '\n';
    std::istringstream lines(recording::FaultReportText(report));
    for (std::string line; std::getline(lines, line);) spdlog::warn("{}", line);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  if (show.plot && Plot(plan.out) != 0) return 1;
  if (failed) spdlog::error("the run is not finite (summary.json: first_non_finite): exit 1");
  return failed ? 1 : 0;
}

// Every credential this host's processes will use, checked before anything starts, and the
// launch's own identity; false (said) where one is refused.
bool EnableSecurity(const launch::Plan& plan) {
  try {
    const security::Mode mode = security::ModeFromString(plan.security_mode);
    // A credential that expires before the run could end is flown with, and said: the
    // sessions made at the start go on, but a participant that joins later (a restarted
    // component, a monitor, a host that comes late) is refused. The bound is generous: the
    // peer timeout, twice the horizon (a secured lockstep run went at about half real time
    // on the reference machine) and a minute.
    const double may_last_s = plan.peer_timeout_s + 2.0 * plan.horizon_s + 60.0;
    const std::time_t end = std::time(nullptr) + static_cast<std::time_t>(may_last_s);
    for (const auto& p : plan.local) {
      const security::Credentials c = security::Load(plan.security_dir, p, mode);
      if (c.expires < end) {
        spdlog::warn(
            "{}: the credentials of {} expire before this run may end (within {:.0f} s): a "
            "participant that joins after that (a restarted component, a monitor) is refused; "
            "renew them with `shipland security renew`",
            c.expiring, p, may_last_s);
      }
    }
    security::Enable(plan.security_dir, plan.host, sim::topology::kLaunchTool, mode);
  } catch (const security::SecurityError& e) {
    spdlog::error("{}", e.what());
    return false;
  }
  spdlog::info("DDS Security ({}): every process joins with its identity from {}",
               plan.security_mode, plan.security_dir);
  return true;
}

// This host's transport and discovery, as profiles every process here loads; false (said)
// where they cannot be written.
bool UseHostProfiles(const launch::Plan& plan, int domain) {
  if (plan.host_profiles.empty()) return true;
  const config::HostConfig& me = plan.me();
  try {
    launch::WriteHostProfiles(dds::DefaultQosFile(), me, plan.server_address, plan.host_profiles);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return false;
  }
  setenv("SHIPLAND_QOS_FILE", plan.host_profiles.c_str(), 1);
  spdlog::info(
      "host {}: transport {}, discovery {}; profiles in {} (watch this host with "
      "`shipland monitor --domain {} --qos {}`)",
      me.name, config::ToString(me.transport),
      me.discovery.kind == config::DiscoveryConfig::Kind::kServer
          ? fmt::format("server {}:{}", plan.server_address, me.discovery.server_port)
          : std::string("multicast"),
      plan.host_profiles, domain, plan.host_profiles);
  return true;
}

// What starts here, and what this host waits for.
void SayWhatStarts(const launch::Plan& plan, const launch::Request& o, int domain) {
  spdlog::info("launching {} in {} mode on domain {}: {} s in {} steps; logs in {}", o.scenario,
               sim::ToString(plan.mode), domain, plan.horizon_s, plan.steps, plan.logs);
  if (!plan.deployed) return;
  std::string here, there;
  for (const auto& p : plan.local) here += (here.empty() ? "" : ", ") + p;
  for (const auto& c : plan.remote) there += (there.empty() ? "" : ", ") + plan.Where(c);
  spdlog::info("host {} of {}: starting {}{}", plan.me().name, plan.deployment.file, here,
               there.empty() ? ""
                             : "; waiting up to " + fmt::format("{}", plan.peer_timeout_s) +
                                   " s for " + there);
}

int RunLaunch(const launch::Request& o, const Display& show) {
  launch::Plan plan;
  try {
    plan = launch::MakePlan(o);
  } catch (const launch::PlanError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  if (!plan.security_dir.empty() && !EnableSecurity(plan)) return 2;
  int lock_fd = -1;
  int domain = plan.domain;
  try {
    if (domain < 0) domain = launch::ClaimFreeDomain(&lock_fd);
    std::filesystem::create_directories(plan.out);
    std::filesystem::create_directories(plan.logs);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  setenv("SKIP_DEFAULT_XML_FILE", "1", 1);  // a stray DEFAULT_FASTRTPS_PROFILES.xml changes nothing
  if (!UseHostProfiles(plan, domain)) return 1;
  const config::HostConfig& me = plan.me();
  WarnSmallSocketBuffers();
  // Told to `shipland monitor` on this machine, which then needs no --domain.
  const launch::LaunchRegistration registration(launch::LaunchRecord{
      static_cast<long>(getpid()), domain, o.scenario, plan.out, me.name, plan.host_profiles});
  struct sigaction sa {};
  sa.sa_handler = OnInterrupt;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  SayWhatStarts(plan, o, domain);
  const auto start = Clock::now();
  int rc = 1;
  try {
    dds::FastDdsLogGuard log_guard;
    launch::Supervisor supervisor(plan, o, domain, resources::ExecutableDir());
    rc = supervisor.Run(g_interrupted, show.progress);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    rc = 1;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  if (rc != 0) {
    // What was recorded of a failed run is exported all the same: the summary says how far it
    // got and what went wrong (a NaN, a sample outside the envelope); the launch still fails.
    std::error_code ec;
    if (plan.record_here && std::filesystem::exists(plan.recording, ec)) {
      spdlog::warn("the run failed; exporting what was recorded into {}", plan.out);
      ExportRun(plan, Display{false, false}, wall);
    }
    if (lock_fd >= 0) close(lock_fd);
    return rc;
  }
  if (!plan.record_here) {
    spdlog::info("host {}: its part is done after {:.2f} s (the recording is on {})", me.name, wall,
                 plan.deployment.placement.at(sim::topology::kRecorder));
    if (lock_fd >= 0) close(lock_fd);
    return 0;
  }
  rc = ExportRun(plan, show, wall);
  if (lock_fd >= 0) close(lock_fd);
  return rc;
}

// A replayed vessel stream instead of the scenario's vessel.source.
void AddReplayOptions(CLI::App& app, launch::Request& o) {
  app.add_option("--vessel-replay", o.vessel_replay,
                 "replay this shipland recording (.sqlite), MCAP file (a ROS 2 bag's "
                 "nav_msgs/msg/Odometry, shipland's export) or CSV motion log as the vessel's "
                 "motion (overrides vessel.source)")
      ->check(CLI::ExistingFile);
  app.add_option("--replay-topic", o.replay_topic,
                 "MCAP replay: the topic (default: the file's only Odometry or VesselState "
                 "topic)");
  app.add_option("--rate", o.rate,
                 "realtime replay: stream seconds per run second (0.5, 2, ...; 0 = as fast as "
                 "possible)")
      ->check(CLI::Range(0.0, 1.0e9));
  app.add_option("--start", o.start_s, "replay: stream time at run time 0 (s)")
      ->check(CLI::Range(-1.0e9, 1.0e9));
  app.add_option("--end", o.end_s, "replay: stream time where the stream ends (s)")
      ->check(CLI::Range(-1.0e9, 1.0e9));
  app.add_flag("--loop", o.loop, "replay: start the stream again at its end");
}

// A second instance of components, and their restart.
void AddStandbyOptions(CLI::App& app, launch::Request& o) {
  app.add_option("--standby", o.standby,
                 "a second instance of each of these components (vessel_motion, "
                 "disturbance_observer, landing_controller), on the same inputs: every reader "
                 "changes over to it when the first sends nothing valid for one deadline "
                 "(docs/standby.md); replaces the scenario's standby.components");
  app.add_option("--restart", o.restart,
                 "start the process of each of these components again when it dies (each has "
                 "a --standby): it rejoins as the standby from the other instance's state and "
                 "takes over at the next failover (docs/standby.md); replaces the scenario's "
                 "standby.restart");
}

}  // namespace

Action AddLaunchCommand(CLI::App& app) {
  auto o = std::make_shared<launch::Request>();
  auto show = std::make_shared<Display>();
  CLI::App* sub = app.add_subcommand(
      "launch",
      "Run a scenario as the four DDS component processes plus the recorder on this machine "
      "(with --deploy M --host H: the part of a deployment that host H runs); writes "
      "DIR/recording.sqlite, DIR/trajectory.csv, DIR/summary.json, the figures and DIR/logs/ "
      "(on the host with the recorder)");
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
      ->check(CLI::Range(1.0e-9, 1.0e9));
  AddReplayOptions(*sub, *o);
  sub->add_option("--deploy", o->deploy,
                  "deployment manifest (deploy/local.yaml, deploy/ship-air.yaml): which host runs "
                  "what, with which transport and discovery")
      ->check(CLI::ExistingFile);
  sub->add_option("--host", o->host,
                  "with --deploy: the manifest host this machine is; starts that host's part only")
      ->needs("--deploy");
  sub->add_option("--peer-timeout", o->peer_timeout_s,
                  "with --deploy: seconds to wait for the components of the other hosts "
                  "(default: the manifest's peer_timeout_s, else 60)")
      ->needs("--deploy")
      ->check(CLI::Range(1.0e-9, 1.0e9));
  sub->add_option("--faults", o->faults_file,
                  "a fault schedule to apply (YAML with faults:, see docs/failsafe.md), beside "
                  "the scenario's faults:; realtime only, but for a kill of a component that has "
                  "a standby (at the step of its at_s in lockstep)")
      ->check(CLI::ExistingFile);
  AddStandbyOptions(*sub, *o);
  sub->add_flag("--stop-on-recorder-loss", o->stop_on_recorder_loss,
                "realtime: end the run when the recorder dies (by default the flight goes on "
                "and the launch fails at its end)");
  sub->add_option("--nice", o->nice_increment,
                  "niceness added to the launcher's for every process it starts (negative: "
                  "before other work on this machine; needs root or CAP_SYS_NICE, else a "
                  "warning; 0 keeps the launcher's)")
      ->capture_default_str()
      ->check(CLI::Range(-20, 19));
  AddSecurityOptions(*sub, &o->security_dir, &o->security_mode,
                     "every process it starts (and the launch itself) joins with its own "
                     "identity and permissions (overrides the manifest's security:)");
  sub->add_flag("!--no-plot", show->plot, "do not write the figures");
  sub->add_flag("!--no-progress", show->progress, "do not show progress on stderr");
  return [o, show] { return RunLaunch(*o, *show); };
}

}  // namespace shipland::tools
