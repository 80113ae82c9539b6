#include "shipland/launch/plan.hpp"

#include <unistd.h>

#include <spdlog/fmt/fmt.h>
#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "shipland/dds/participant.hpp"
#include "shipland/launch/deploy_profiles.hpp"
#include "shipland/security/security.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::launch {

namespace {

// An executable on PATH, as execv needs it.
std::string FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  const std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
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

}  // namespace

bool Plan::IsLocal(const std::string& process) const {
  // A standby runs where the manifest places it, else where its component does.
  const std::string component = deployment.placement.count(process)
                                    ? process
                                    : sim::topology::SplitInstanceName(process).first;
  return std::find(local.begin(), local.end(), component) != local.end();
}

std::string Plan::Where(const std::string& component) const {
  const std::string& h = deployment.placement.at(component);
  const config::HostConfig* hc = deployment.FindHost(h);
  std::string addr = hc && !hc->address.empty() ? " (" + hc->address + ")" : "";
  if (hc && addr.empty() && !hc->interface_name.empty()) addr = " (" + hc->interface_name + ")";
  return component + " on " + h + addr;
}

namespace {

// The schedule against the run: in lockstep only kills (at the step of their time), and a
// standby's fault only where the component runs one.
void CheckFaults(const Plan& p) {
  const sim::StandbySettings& standby = p.scenario.standby;
  for (const auto& f : p.faults) {
    const auto [component, instance] = sim::topology::SplitInstanceName(f.target);
    if (instance == 1 && !standby.Has(component)) {
      throw PlanError(f.where + ": faults: target " + f.target + ": " + component +
                      " runs no standby in this run (--standby " + component +
                      ", or standby.components)");
    }
    if (p.mode != sim::TimingMode::kRealtime && f.kind != config::FaultSpec::Kind::kKill) {
      throw PlanError(f.where + ": faults: " + config::ToString(f.kind) +
                      " applies to realtime runs (in lockstep nothing is ever stale, and a lost "
                      "sample stalls every process; a kill applies at the step of its at_s, for "
                      "a standby to take over): run with --mode realtime");
    }
    if (p.mode != sim::TimingMode::kRealtime && !standby.Has(component)) {
      throw PlanError(f.where + ": faults: kill " + f.target +
                      ": in lockstep a killed component stalls the run unless it has a standby "
                      "(--standby " +
                      component + "), or run with --mode realtime");
    }
  }
}

// The scenario (with the request's mode), the deployment and the fault schedule, read.
void ReadInputs(const Request& r, Plan& p) {
  try {
    p.scenario = config::LoadScenarioFile(r.scenario, {r.mode, 0.0, r.standby, r.restart});
    p.deployment =
        r.deploy.empty() ? config::LocalDeployment() : config::LoadDeploymentFile(r.deploy);
    p.faults = p.scenario.faults;
    if (!r.faults_file.empty()) {
      for (const auto& f : config::LoadFaultsFile(r.faults_file)) p.faults.push_back(f);
      std::stable_sort(p.faults.begin(), p.faults.end(),
                       [](const auto& a, const auto& b) { return a.at_s < b.at_s; });
    }
    // A standby the manifest places runs, so that every host agrees on the list.
    for (const auto& c : p.deployment.PlacedStandbys()) {
      if (!p.scenario.standby.Has(c)) p.scenario.standby.components.push_back(c);
    }
    config::CheckStandby(p.scenario, r.standby.empty() ? r.scenario : "--standby");
  } catch (const config::ConfigError& e) {
    throw PlanError(e.what());
  }
  p.mode = p.scenario.timing.mode;
  CheckFaults(p);
  p.steps = p.scenario.scenario.ControlSteps();
  p.horizon_s = static_cast<double>(p.steps) * p.scenario.scenario.sim.control_dt_s;
  p.deployed = !r.deploy.empty();
}

// This host: which it is, what it runs, what the others run, its addresses and the domain.
void PlaceHost(const Request& r, Plan& p) {
  const config::Deployment& d = p.deployment;
  p.host = r.host;
  if (p.host.empty()) {
    if (d.hosts.size() != 1) {
      throw PlanError(fmt::format("{} names {} hosts ({}): say which this one is with --host",
                                  d.file, d.hosts.size(), d.HostNames()));
    }
    p.host = d.hosts.front().name;
  }
  if (d.FindHost(p.host) == nullptr) {
    throw PlanError(
        fmt::format("--host {}: not a host of {}; hosts: {}", p.host, d.file, d.HostNames()));
  }
  p.local = d.On(p.host);
  if (p.local.empty()) {
    throw PlanError(
        fmt::format("{}: host {} runs nothing (no component is assigned to it)", d.file, p.host));
  }
  for (const auto& c : sim::topology::RoleNames()) {
    if (d.placement.at(c) != p.host) p.remote.push_back(c);
    const std::string standby = sim::topology::InstanceName(c, 1);
    if (p.scenario.standby.Has(c) && !p.IsLocal(standby)) p.remote.push_back(standby);
  }
  p.peer_timeout_s = r.peer_timeout_s.value_or(d.peer_timeout_s);
  try {
    HostAddress(p.me());  // an interface: must exist here
    if (p.me().discovery.kind == config::DiscoveryConfig::Kind::kServer) {
      p.server_address = HostAddress(*d.FindHost(p.me().discovery.server_host));
    }
  } catch (const std::exception& e) {
    throw PlanError(d.file + ": " + e.what());
  }
  p.domain = r.domain >= 0 ? r.domain : d.domain.value_or(-1);
  if (p.domain < 0 && p.SeveralHosts()) {
    throw PlanError(fmt::format(
        "{}: the hosts of a deployment must agree on a DDS domain: set domain: in the manifest "
        "or pass --domain",
        d.file));
  }
}

// DDS Security: this host's directory of credentials and the mode.
void PlaceSecurity(const Request& r, Plan& p) {
  const config::Deployment& d = p.deployment;
  if (r.security_dir.empty() && !d.security) return;
  const std::string dir = !r.security_dir.empty() ? r.security_dir : d.security->dir;
  p.security_mode = !r.security_mode.empty() ? r.security_mode
                    : d.security             ? d.security->mode
                                             : "encrypt";
  if (p.me().discovery.kind == config::DiscoveryConfig::Kind::kServer) {
    throw PlanError(d.file +
                    ": DDS Security with discovery.kind server is not supported: Debian's "
                    "fast-discovery-server joins without credentials; use kind multicast");
  }
  try {
    p.security_dir = security::HostDirectory(dir, p.host);
  } catch (const security::SecurityError& e) {
    throw PlanError(std::string("security: ") + e.what());
  }
}

}  // namespace

Plan MakePlan(const Request& r) {
  Plan p;
  ReadInputs(r, p);
  PlaceHost(r, p);
  const std::filesystem::path out(r.out);
  const std::filesystem::path log_dir(p.me().log_dir);
  p.out = out.string();
  p.logs = (log_dir.is_absolute() ? log_dir : out / log_dir).string();
  p.recording = (out / "recording.sqlite").string();
  p.record_here = p.IsLocal(sim::topology::kRecorder);
  PlaceSecurity(r, p);
  // A deployed host always writes its profiles, so that a monitor there joins with the same.
  if (p.deployed || NeedsOwnProfiles(p.me())) {
    p.host_profiles = std::filesystem::absolute(out / ("fastdds_" + p.host + ".xml")).string();
  }
  return p;
}

namespace {

std::string Joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& c : names) out += (out.empty() ? "" : ",") + c;
  return out;
}

std::string StandbyArgument(const Plan& p) {
  return Joined(p.scenario.standby.components);
}

// vessel_motion's replay options of the request.
void AddVesselOptions(const Request& r, const std::string& name, ProcessSpec& c) {
  if (name != sim::topology::kVesselMotion) return;
  if (!r.vessel_replay.empty()) {
    c.argv.insert(c.argv.end(), {"--replay", std::filesystem::absolute(r.vessel_replay).string()});
  }
  if (!r.replay_topic.empty()) c.argv.insert(c.argv.end(), {"--replay-topic", r.replay_topic});
  if (r.rate) c.argv.insert(c.argv.end(), {"--rate", fmt::format("{}", *r.rate)});
  if (r.start_s) c.argv.insert(c.argv.end(), {"--start", fmt::format("{}", *r.start_s)});
  if (r.end_s) c.argv.insert(c.argv.end(), {"--end", fmt::format("{}", *r.end_s)});
  if (r.loop) c.argv.insert(c.argv.end(), {"--at-end", "loop"});
}

}  // namespace

std::vector<ProcessSpec> Processes(const Plan& p, const Request& r, int domain,
                                   const std::string& bin) {
  const config::HostConfig& me = p.me();
  const std::filesystem::path logs(p.logs);
  auto log_of = [&](const std::string& name) { return (logs / (name + ".log")).string(); };
  std::vector<ProcessSpec> out;
  // The discovery server first, when this host serves it.
  if (me.discovery.kind == config::DiscoveryConfig::Kind::kServer &&
      me.discovery.server_host == me.name && me.discovery.start_server) {
    // The server itself, not `fastdds discovery`: that Python front end runs it as a child of
    // its own, which lived on when the launch died (the front end got the launch's SIGTERM and
    // went, the server stayed and held the port for the next launch).
    out.push_back({"discovery_server",
                   {FindOnPath("fast-discovery-server"), "-i", "0", "-l", p.server_address, "-p",
                    std::to_string(me.discovery.server_port)},
                   log_of("discovery_server")});
  }
  // The recorder next, so that it is subscribed before the first sample.
  if (p.record_here) {
    ProcessSpec rec{
        sim::topology::kRecorder,
        {bin + "/shipland", "--log-level", r.log_level, "record", "--config", r.scenario,
         "--domain", std::to_string(domain), "--mode", sim::ToString(p.mode), "--out", p.recording},
        log_of(sim::topology::kRecorder)};
    if (p.deployed) rec.argv.insert(rec.argv.end(), {"--host-name", me.name});
    if (dds::Ros2Names()) rec.argv.insert(rec.argv.begin() + 1, "--ros2-names");
    if (!p.security_dir.empty()) {
      rec.argv.insert(rec.argv.end(),
                      {"--security", p.security_dir, "--security-mode", p.security_mode});
    }
    if (const std::string s = StandbyArgument(p); !s.empty()) {
      rec.argv.insert(rec.argv.end(), {"--standby", s});
    }
    out.push_back(rec);
  }
  std::vector<std::string> common = {"--config",       r.scenario,
                                     "--domain",       std::to_string(domain),
                                     "--mode",         sim::ToString(p.mode),
                                     "--log-level",    r.log_level,
                                     "--with-recorder"};
  if (p.deployed) common.insert(common.end(), {"--host-name", me.name});
  if (dds::Ros2Names()) common.push_back("--ros2-names");
  if (p.SeveralHosts()) {
    // The components of the other hosts may start later: wait for them as long as for peers.
    common.insert(common.end(),
                  {"--startup-timeout",
                   fmt::format("{}", p.scenario.timing.startup_timeout_s + p.peer_timeout_s)});
  }
  if (!p.deployment.clocks_synchronised) common.push_back("--clocks-unsynchronised");
  if (!p.security_dir.empty()) {
    common.insert(common.end(), {"--security", p.security_dir, "--security-mode", p.security_mode});
  }
  if (!r.faults_file.empty()) {
    common.insert(common.end(), {"--faults", std::filesystem::absolute(r.faults_file).string()});
  }
  const std::string standby = StandbyArgument(p);
  if (!standby.empty()) common.insert(common.end(), {"--standby", standby});
  const std::string restart = Joined(p.scenario.standby.restart);
  if (!restart.empty()) common.insert(common.end(), {"--restart", restart});
  for (const auto& name : sim::topology::RoleNames()) {
    ProcessSpec c{name, {bin + "/" + name}, log_of(name)};
    c.argv.insert(c.argv.end(), common.begin(), common.end());
    AddVesselOptions(r, name, c);
    if (p.IsLocal(name)) out.push_back(c);
    // Its standby: the same process as instance 1 (docs/standby.md).
    const std::string standby_name = sim::topology::InstanceName(name, 1);
    if (!p.scenario.standby.Has(name) || !p.IsLocal(standby_name)) continue;
    ProcessSpec s{standby_name, c.argv, log_of(name + ".standby")};
    s.argv.insert(s.argv.end(), {"--instance", "1"});
    out.push_back(s);
  }
  return out;
}

}  // namespace shipland::launch
