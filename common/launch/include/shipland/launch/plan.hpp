// What `shipland launch` starts where, derived from the scenario, the deployment manifest and
// the command line, before anything runs: a pure value that unit tests check. The supervisor
// (supervisor.hpp) carries it out.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "shipland/config/deployment.hpp"
#include "shipland/config/scenario_config.hpp"

namespace shipland::launch {

// A launch that cannot be made as asked: one line for the user, exit status 2.
class PlanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What the user asked for.
struct Request {
  std::string scenario;
  std::string out = "out/launch";
  std::string mode;  // empty: the scenario's
  int domain = -1;   // < 0: the manifest's, else a free one
  std::string log_level = "info";
  double status_timeout_s = 3.0;
  // Vessel replay (vessel_motion only).
  std::string vessel_replay;
  std::string replay_topic;  // MCAP replay: its topic
  std::optional<double> rate, start_s, end_s;
  bool loop = false;
  // Deployment over hosts.
  std::string deploy;  // empty: everything on this machine (config::LocalDeployment)
  std::string host;
  std::optional<double> peer_timeout_s;
  // Faults (docs/failsafe.md): a schedule beside the scenario's faults:.
  std::string faults_file;
  // Realtime: the recorder's death ends the run (by default it is reported and the flight
  // goes on: the recorder is not flight-critical).
  bool stop_on_recorder_loss = false;
  // Added to the launcher's niceness for every process it starts: the flight stack and its
  // recorder come before other work on the machine (tests/integration/recorder_load.sh:
  // with two busy processes beside a 1 kHz run, the recorder at the same priority fell behind
  // and lost samples in about half the runs, at -5 in none).
  int nice_increment = -5;
  // DDS Security (shipland security init): overrides the manifest's security:.
  std::string security_dir;
  std::string security_mode;  // empty: the manifest's, else encrypt
  // --standby: the components that run a second instance (replaces the scenario's
  // standby.components, docs/standby.md).
  std::string standby;
  // --restart: the components whose dead process the launch starts again, to rejoin as the
  // standby (replaces the scenario's standby.restart; each needs a standby).
  std::string restart;
};

// One process to start: its name, its command line and where its output goes.
struct ProcessSpec {
  std::string name;
  std::vector<std::string> argv;
  std::string log_path;
};

struct Plan {
  config::ScenarioConfig scenario;  // as read (timing.mode set from the request)
  sim::TimingMode mode = sim::TimingMode::kLockstep;
  std::int64_t steps = 0;
  double horizon_s = 0.0;

  config::Deployment deployment;
  std::string host;                 // this machine's host of the manifest
  bool deployed = false;            // --deploy was given
  std::vector<std::string> local;   // processes started here (components and the recorder)
  std::vector<std::string> remote;  // components of the other hosts, watched by their status
  std::string server_address;       // the discovery server's, or empty
  double peer_timeout_s = 60.0;
  int domain = -1;  // the request's or the manifest's; < 0: claim a free one

  std::string out, logs, recording;
  std::string host_profiles;  // this host's Fast DDS profile file to write; empty: the project's
  bool record_here = false;
  // The fault schedule: the scenario's and the --faults file's, in time order. This host's
  // launch applies the freeze and kill faults of its own components and starts the second
  // writers; the writing component applies the topic faults.
  std::vector<config::FaultSpec> faults;
  // DDS Security: this host's directory of credentials (absolute; empty: unsecured) and mode.
  std::string security_dir;
  std::string security_mode;

  const config::HostConfig& me() const { return *deployment.FindHost(host); }
  bool IsLocal(const std::string& process) const;
  bool SeveralHosts() const { return deployment.hosts.size() > 1; }
  // "vessel_motion on ship (10.77.0.1)".
  std::string Where(const std::string& component) const;
};

// Reads the scenario and the manifest and decides; throws PlanError (with config::ConfigError's
// text for a bad file) for what cannot run. Resolves interface names on this machine.
Plan MakePlan(const Request& request);

// The processes of this host, in start order (discovery server, recorder, components), on
// domain, with the executables in bin_dir.
std::vector<ProcessSpec> Processes(const Plan& plan, const Request& request, int domain,
                                   const std::string& bin_dir);

}  // namespace shipland::launch
