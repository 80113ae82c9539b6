// The whole main of a component process: command line, logging, signals, credentials, the
// binding, and the bounded teardown.
#include "shipland/components/component.hpp"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>

#include "shipland/dds/fastdds_log.hpp"
#include "shipland/dds/teardown.hpp"
#include "shipland/security/security.hpp"

namespace shipland::components {

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) {
  g_stop.store(true);
}
}  // namespace

bool Component::StopRequested() {
  return g_stop.load();
}

namespace {

// The options every component has.
void AddOptions(CLI::App& app, Options& o) {
  app.add_option("--config", o.config, "scenario file, e.g. configs/paper.yaml")->required();
  app.add_option("--domain", o.domain, "DDS domain id")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error or off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.add_option("--mode", o.mode, "override the scenario's timing.mode")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--qos", o.qos_file, "Fast DDS XML QoS profile file (default: the project's)");
  app.add_flag("--with-recorder", o.with_recorder,
               "a recorder reads every output: wait until it is subscribed before the first step");
  app.add_option("--startup-timeout", o.startup_timeout_s,
                 "seconds to wait for every peer before the first step (default: the scenario's "
                 "timing.startup_timeout_s)")
      ->check(CLI::Range(1.0e-9, 1.0e9));
  app.add_option("--host-name", o.host_name,
                 "the host named in ComponentStatus (default: this machine's host name)");
  app.add_flag("!--clocks-unsynchronised", o.clocks_synchronised,
               "this host's clock is not synchronised with the others': ComponentStatus says so "
               "and the monitor marks cross-host latency as unusable");
  app.add_option("--faults", o.faults_file,
                 "a fault schedule (YAML with faults:) to apply beside the scenario's: this "
                 "component applies the drop, delay and corrupt faults of the topics it writes")
      ->check(CLI::ExistingFile);
  app.add_option(
      "--security", o.security_dir,
      "DDS Security: a host's directory from `shipland security init` (or the init "
      "directory); the component joins with its own identity and permissions, and "
      "refuses to start (exit 2) when a file is missing, expired or not signed by its CA");
  app.add_option("--security-mode", o.security_mode,
                 "which of the directory's governance documents applies: encrypt (default), "
                 "sign, message-encrypt, message-sign or clear-steps (docs/security.md)")
      ->check(CLI::IsMember(security::ModeNames()));
  app.add_option("--instance", o.instance,
                 "which instance of this component the process is: 0 (default) or 1, its "
                 "standby (docs/standby.md)")
      ->check(CLI::Range(0, 1));
  app.add_option("--standby", o.standby,
                 "the components of the run that have a standby, e.g. "
                 "landing_controller,disturbance_observer (replaces the scenario's "
                 "standby.components; every process of the run must be given the same)");
  app.add_option("--restart", o.restart,
                 "the components of the run that the launch starts again when they die, e.g. "
                 "landing_controller (replaces the scenario's standby.restart; each has a "
                 "standby; every process of the run must be given the same)");
  app.add_flag("--rejoin", o.rejoin,
               "this process was started again after its component's process died: it takes "
               "the other instance's state (RoleState) before its first step and publishes "
               "nothing until then (docs/standby.md)");
  app.add_option("--run-start", o.run_start_steady_ns,
                 "when the run began on this machine's steady clock (ns; the launch gives it to "
                 "a restarted process, whose readers then judge a step's lead from it)");
}

}  // namespace

int RunComponent(int argc, char** argv, const std::string& name,
                 const std::function<int(Component&)>& body,
                 const std::function<void(CLI::App&)>& add_options) {
  dds::InstallLastResort(name);
  const sim::topology::RoleSpec& role = sim::topology::Role(name);
  CLI::App app{std::string(role.side) == "ship" ? std::string("Ship side: ") + role.summary
                                                : std::string("Air side: ") + role.summary,
               name};
  Options o;
  AddOptions(app, o);
  bool ros2_names = false;
  app.add_flag("--ros2-names", ros2_names,
               "ROS 2 names on the wire (rt/shipland/..., shipland_msgs::msg::dds_::..._), as "
               "every process of the run must have: `shipland launch --ros2-names` passes it on");
  if (add_options) add_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  dds::UseRos2Names(ros2_names);
  spdlog::set_level(spdlog::level::from_str(o.log_level));
  spdlog::set_pattern("[%H:%M:%S.%e] [" + name + "] [%^%l%$] %v");
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  dds::FastDdsLogGuard log_guard;
  if (!o.security_dir.empty()) {
    try {
      // A standby joins with an identity of its own (NAME#standby).
      security::Enable(o.security_dir, o.host_name.empty() ? "local" : o.host_name,
                       sim::topology::InstanceName(name, o.instance),
                       security::ModeFromString(o.security_mode));
    } catch (const security::SecurityError& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
  }
  try {
    auto c = std::make_unique<Component>(name, o);
    for (const auto& w : c->config().warnings) spdlog::debug("{}", w);
    const int rc = body(*c);
    // Its samples are out and acknowledged (Finish): a middleware that hangs in its teardown
    // does not keep the process.
    if (!dds::TearDownWithin(name, dds::kTeardownBoundS, [&c] { c.reset(); })) {
      dds::ExitNow(rc);
    }
    return rc;
  } catch (const config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    spdlog::error("out of memory");
    return 1;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

}  // namespace shipland::components
