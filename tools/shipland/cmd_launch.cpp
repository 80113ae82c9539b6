// `shipland launch`: the four component processes and the recorder on this machine, on a free
// DDS domain; then trajectory.csv, summary.json and the figures from the recording. With
// --deploy M --host H, the processes the manifest places on H only, with H's transport and
// discovery; the components of the other hosts are waited for through their ComponentStatus.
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
#include <set>
#include <thread>

#include "ShiplandTypesPubSubTypes.h"
#include "commands.hpp"
#include "deploy_profiles.hpp"
#include "process.hpp"
#include "progress.hpp"
#include "shipland/config/deployment.hpp"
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

const std::vector<std::string> kComponents = sim::topology::RoleNames();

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
  // Deployment over hosts.
  std::string deploy;
  std::string host;
  std::optional<double> peer_timeout_s;
};

// What the launch needs to know of the deployment, resolved for this host.
struct HostPlan {
  config::Deployment deployment;
  const config::HostConfig* host = nullptr;
  std::vector<std::string> local;   // processes started here
  std::vector<std::string> remote;  // components of the other hosts, watched by their status
  std::string server_address;       // discovery server's, or empty
  double peer_timeout_s = 60.0;
  bool deployed = false;  // --deploy was given
};

// An executable on PATH, as execv needs it.
std::string FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::filesystem::path candidate =
        std::filesystem::path(dirs.substr(start, end - start)) / name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  throw std::runtime_error(name + " is not on PATH (Debian package fastdds-tools)");
}

// Returns 0 and fills plan, or the exit status after logging why not.
int PlanHost(const LaunchOptions& o, HostPlan* plan) {
  try {
    plan->deployment =
        o.deploy.empty() ? config::LocalDeployment() : config::LoadDeploymentFile(o.deploy);
  } catch (const config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  plan->deployed = !o.deploy.empty();
  const config::Deployment& d = plan->deployment;
  std::string host = o.host;
  if (host.empty()) {
    if (d.hosts.size() != 1) {
      spdlog::error("{} names {} hosts ({}): say which this one is with --host", d.file,
                    d.hosts.size(), d.HostNames());
      return 2;
    }
    host = d.hosts.front().name;
  }
  plan->host = d.FindHost(host);
  if (plan->host == nullptr) {
    spdlog::error("--host {}: not a host of {}; hosts: {}", host, d.file, d.HostNames());
    return 2;
  }
  plan->local = d.On(host);
  if (plan->local.empty()) {
    spdlog::error("{}: host {} runs nothing (no component is assigned to it)", d.file, host);
    return 2;
  }
  for (const auto& c : kComponents) {
    if (d.placement.at(c) != host) plan->remote.push_back(c);
  }
  plan->peer_timeout_s = o.peer_timeout_s.value_or(d.peer_timeout_s);
  try {
    HostAddress(*plan->host);  // an interface: must exist here
    if (plan->host->discovery.kind == config::DiscoveryConfig::Kind::kServer) {
      plan->server_address = HostAddress(*d.FindHost(plan->host->discovery.server_host));
    }
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", d.file, e.what());
    return 2;
  }
  return 0;
}

// "vessel_motion on ship (10.77.0.1)".
std::string Where(const HostPlan& p, const std::string& component) {
  const std::string& h = p.deployment.placement.at(component);
  const config::HostConfig* hc = p.deployment.FindHost(h);
  std::string addr = hc && !hc->address.empty() ? " (" + hc->address + ")" : "";
  if (hc && addr.empty() && !hc->interface_name.empty()) addr = " (" + hc->interface_name + ")";
  return component + " on " + h + addr;
}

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

  HostPlan plan;
  if (const int rc = PlanHost(o, &plan); rc != 0) return rc;
  const config::HostConfig& me = *plan.host;
  const bool several_hosts = plan.deployment.hosts.size() > 1;

  int lock_fd = -1;
  int domain = o.domain >= 0 ? o.domain : plan.deployment.domain.value_or(-1);
  if (domain < 0 && several_hosts) {
    spdlog::error(
        "{}: the hosts of a deployment must agree on a DDS domain: set domain: in "
        "the manifest or pass --domain",
        plan.deployment.file);
    return 2;
  }
  try {
    if (domain < 0) domain = ClaimFreeDomain(&lock_fd);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  const std::filesystem::path out(o.out);
  const std::filesystem::path logs = std::filesystem::path(me.log_dir).is_absolute()
                                         ? std::filesystem::path(me.log_dir)
                                         : out / me.log_dir;
  std::filesystem::create_directories(logs);
  const std::string recording = (out / "recording.sqlite").string();
  const std::string bin = ExecutableDir();
  setenv("SKIP_DEFAULT_XML_FILE", "1", 1);  // a stray DEFAULT_FASTRTPS_PROFILES.xml changes nothing
  // This host's transport and discovery, as profiles every process here loads.
  if (NeedsOwnProfiles(me)) {
    const std::string xml =
        std::filesystem::absolute(out / ("fastdds_" + me.name + ".xml")).string();
    try {
      WriteHostProfiles(dds::DefaultQosFile(), me, plan.server_address, xml);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return 1;
    }
    setenv("SHIPLAND_QOS_FILE", xml.c_str(), 1);
    spdlog::info(
        "host {}: transport {}, discovery {}; profiles in {} (watch this host with "
        "`shipland monitor --domain {} --qos {}`)",
        me.name, config::ToString(me.transport),
        me.discovery.kind == config::DiscoveryConfig::Kind::kServer
            ? fmt::format("server {}:{}", plan.server_address, me.discovery.server_port)
            : std::string("multicast"),
        xml, domain, xml);
  }

  struct sigaction sa {};
  sa.sa_handler = OnInterrupt;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  spdlog::info("launching {} in {} mode on domain {}: {} s in {} steps; logs in {}", o.scenario,
               mode, domain, horizon, steps, logs.string());
  if (plan.deployed) {
    std::string here, there;
    for (const auto& p : plan.local) here += (here.empty() ? "" : ", ") + p;
    for (const auto& c : plan.remote) there += (there.empty() ? "" : ", ") + Where(plan, c);
    spdlog::info("host {} of {}: starting {}{}", me.name, plan.deployment.file, here,
                 there.empty() ? ""
                               : "; waiting up to " + fmt::format("{}", plan.peer_timeout_s) +
                                     " s for " + there);
  }
  auto is_local = [&](const std::string& p) {
    return std::find(plan.local.begin(), plan.local.end(), p) != plan.local.end();
  };
  const bool record_here = is_local("recorder");
  const std::size_t local_components = plan.local.size() - (record_here ? 1 : 0);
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

    std::vector<std::string> common = {
        "--config", o.scenario,    "--domain",  std::to_string(domain), "--mode",
        mode,       "--log-level", o.log_level, "--with-recorder"};
    if (plan.deployed) common.insert(common.end(), {"--host-name", me.name});
    if (several_hosts) {
      // The components of the other hosts may start later: wait for them as long as for peers.
      common.insert(common.end(),
                    {"--startup-timeout",
                     fmt::format("{}", cfg.timing.startup_timeout_s + plan.peer_timeout_s)});
    }
    if (!plan.deployment.clocks_synchronised) common.push_back("--clocks-unsynchronised");
    // The discovery server first, when this host serves it.
    if (me.discovery.kind == config::DiscoveryConfig::Kind::kServer &&
        me.discovery.server_host == me.name && me.discovery.start_server) {
      Child& server =
          procs.Start("discovery_server",
                      {FindOnPath("fastdds"), "discovery", "-i", "0", "-l", plan.server_address,
                       "-p", std::to_string(me.discovery.server_port)},
                      (logs / "discovery_server.log").string());
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      procs.Poll();
      if (server.exited) {
        spdlog::error("the discovery server did not start: {} (see {})",
                      DescribeExit(server.status), server.log_path);
        return 1;
      }
      spdlog::info("discovery server on {}:{} (pid {})", plan.server_address,
                   me.discovery.server_port, server.pid);
    }
    // The recorder first, so that it is subscribed before the first sample.
    Child* recorder = nullptr;
    if (record_here) {
      std::vector<std::string> rec = {
          bin + "/shipland", "--log-level",          o.log_level, "record", "--config", o.scenario,
          "--domain",        std::to_string(domain), "--mode",    mode,     "--out",    recording};
      recorder = &procs.Start("recorder", rec, (logs / "recorder.log").string());
      const auto ready_by = Clock::now() + std::chrono::seconds(10);
      while (!LogContains(recorder->log_path, "recording domain") && Clock::now() < ready_by &&
             procs.Poll().empty()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      if (recorder->exited || !LogContains(recorder->log_path, "recording domain")) {
        spdlog::error("the recorder did not start (see {})", recorder->log_path);
        return 1;
      }
    }
    for (const auto& name : kComponents) {
      if (!is_local(name)) continue;
      std::vector<std::string> argv = {bin + "/" + name};
      argv.insert(argv.end(), common.begin(), common.end());
      if (name == sim::topology::kVesselMotion) {
        if (!o.vessel_replay.empty()) {
          argv.insert(argv.end(),
                      {"--replay", std::filesystem::absolute(o.vessel_replay).string()});
        }
        if (o.rate) argv.insert(argv.end(), {"--rate", fmt::format("{}", *o.rate)});
        if (o.start_s) argv.insert(argv.end(), {"--start", fmt::format("{}", *o.start_s)});
        if (o.end_s) argv.insert(argv.end(), {"--end", fmt::format("{}", *o.end_s)});
        if (o.loop) argv.insert(argv.end(), {"--at-end", "loop"});
      }
      procs.Start(name, argv, (logs / (name + ".log")).string());
    }

    // Metrics for dashboards, when the scenario asks for them (monitoring.metrics_port).
    std::unique_ptr<monitor::Monitor> watch;
    std::unique_ptr<monitor::MetricsExporter> metrics;
    if (cfg.monitoring.metrics_port > 0) {
      watch = std::make_unique<monitor::Monitor>(
          domain, dds::DefaultQosFile(), kComponents);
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
    const auto peer_timeout = std::chrono::duration<double>(plan.peer_timeout_s);
    std::set<std::string> discovered, silent;
    // The components of the other hosts, through their ComponentStatus: discovered within the
    // peer timeout, and publishing until they stop. Counts the problems it logged.
    auto check_remote = [&](Clock::time_point now) {
      int problems = 0;
      std::lock_guard<std::mutex> lock(status_mutex);
      for (const auto& c : plan.remote) {
        const auto it = last_status.find(c);
        if (it == last_status.end()) {
          if (now - start > peer_timeout) {
            const std::string& h = plan.deployment.placement.at(c);
            spdlog::error(
                "{} was not discovered within {:.0f} s: start that host's part there "
                "(shipland launch {} --deploy {} --host {}), or check the network and the "
                "discovery ({})",
                Where(plan, c), peer_timeout.count(), o.scenario, o.deploy, h,
                me.discovery.kind == config::DiscoveryConfig::Kind::kServer
                    ? fmt::format("discovery server at {}:{}", plan.server_address,
                                  me.discovery.server_port)
                    : std::string("multicast on the hosts' network"));
            ++problems;
          }
          continue;
        }
        if (discovered.insert(c).second) spdlog::info("discovered {}", Where(plan, c));
        // Another host's silence may be the network's: warn, and give up only after the peer
        // timeout (a link that comes back brings the streams back without a restart).
        const double silent_s = std::chrono::duration<double>(now - it->second).count();
        if (last_state[c] == msg::STOPPED || now - it->second <= status_timeout) {
          if (silent.erase(c)) spdlog::info("{} is heard again", Where(plan, c));
          continue;
        }
        if (silent.insert(c).second) {
          spdlog::warn("no ComponentStatus from {} for {:.1f} s: is the link to {} down?",
                       Where(plan, c), silent_s, plan.deployment.placement.at(c));
        }
        if (now - it->second > peer_timeout) {
          spdlog::error("{} has been silent for {:.0f} s (the peer timeout)", Where(plan, c),
                        silent_s);
          ++problems;
        }
      }
      return problems;
    };
    std::size_t components_done = 0;
    while (components_done < local_components) {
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
        if (c->name == "discovery_server") {
          spdlog::error("the discovery server {} (see {})", DescribeExit(c->status), c->log_path);
          ++failures;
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
          if (c.exited || c.name == "recorder" || c.name == "discovery_server") continue;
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
      failures += check_remote(now);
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
    while (recorder != nullptr && !recorder->exited && Clock::now() < rec_by) {
      for (Child* c : procs.Poll()) {
        if (c == recorder && !(WIFEXITED(c->status) && WEXITSTATUS(c->status) == 0)) {
          spdlog::error("recorder {} (see {})", DescribeExit(c->status), c->log_path);
          return 1;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (recorder != nullptr && !recorder->exited) {
      spdlog::warn("the recorder had not seen the last step after 15 s: stopping it");
      procs.Stop(*recorder, std::chrono::milliseconds(5000));
    }
    // The discovery server outlives this host's part until the other hosts' components stop
    // (they may still be discovering each other through it).
    for (auto& c : procs.children()) {
      if (c.name != "discovery_server" || c.exited) continue;
      const auto by = Clock::now() + peer_timeout;
      auto others_done = [&] {
        std::lock_guard<std::mutex> lock(status_mutex);
        for (const auto& r : plan.remote) {
          const auto it = last_status.find(r);
          if (it != last_status.end() && last_state[r] != msg::STOPPED &&
              Clock::now() - it->second < status_timeout) {
            return false;
          }
        }
        return true;
      };
      if (!others_done()) spdlog::info("keeping the discovery server until the other hosts stop");
      while (!others_done() && Clock::now() < by && !g_interrupted.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      procs.Stop(c, std::chrono::milliseconds(3000));
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    procs.StopAll(std::chrono::milliseconds(3000));
    return 1;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  if (!record_here) {
    spdlog::info("host {}: its part is done after {:.2f} s (the recording is on {})", me.name, wall,
                 plan.deployment.placement.at("recorder"));
    if (lock_fd >= 0) close(lock_fd);
    return 0;
  }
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
      ->check(CLI::PositiveNumber);
  sub->add_flag("!--no-plot", o->plot, "do not write the figures");
  sub->add_flag("!--no-progress", o->progress, "do not show progress on stderr");
  return [o] { return RunLaunch(*o); };
}

}  // namespace shipland::tools
