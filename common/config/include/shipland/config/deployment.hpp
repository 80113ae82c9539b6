// Deployment manifests (deploy/*.yaml): which host runs which component, and how each host's
// processes discover the others and which transports they use. `shipland launch --deploy M
// --host H` starts the part of H.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "shipland/config/scenario_config.hpp"

namespace shipland::config {

// What a manifest places: the four components and the recorder.
const std::vector<std::string>& DeployableProcesses();

struct DiscoveryConfig {
  enum class Kind { kMulticast, kServer };
  Kind kind = Kind::kMulticast;
  std::string server_host;  // kServer: the manifest host the server listens on
  int server_port = 11811;
  bool start_server = true;  // kServer: that host's launch runs the discovery server itself
};

enum class Transport {
  kShmUdp,  // shared memory (and data-sharing) between processes of a host, UDP to others
  kUdp,     // UDP only, data-sharing off: every sample goes through the network stack
};
const char* ToString(Transport t);

struct HostConfig {
  std::string name;
  std::string address;                    // IPv4, or empty
  std::string interface_name;             // or a network interface whose IPv4 address is meant
  Transport transport = Transport::kUdp;  // the measured choice (configs/qos/shipland_qos.xml)
  DiscoveryConfig discovery;
  std::string log_dir = "logs";  // relative to the launch's --out unless absolute
};

// DDS Security for every process of the deployment (`security:` in the manifest).
struct SecurityConfig {
  std::string dir;  // from `shipland security init`, relative to the manifest's directory
  // Which governance document applies: encrypt, sign, message-encrypt, message-sign or
  // clear-steps (shipland::security::Mode).
  std::string mode = "encrypt";
};

struct Deployment {
  std::string file;
  std::optional<SecurityConfig> security;
  std::optional<int> domain;
  bool clocks_synchronised = true;
  double peer_timeout_s = 60.0;
  std::vector<HostConfig> hosts;
  // process -> host name; a standby (NAME#standby) only where the manifest places it
  std::map<std::string, std::string> placement;

  const HostConfig* FindHost(const std::string& name) const;
  // The processes placed on a host, in DeployableProcesses() order, then the standbys placed
  // there.
  std::vector<std::string> On(const std::string& host) const;
  // The components whose standby the manifest places (each then runs a standby).
  std::vector<std::string> PlacedStandbys() const;
  std::string HostNames() const;  // "ship, air"
};

// Everything on one host called "local", multicast discovery, shared memory + UDP: what
// `shipland launch` does without --deploy.
Deployment LocalDeployment();

// Throws ConfigError naming file, line, key, value and what is allowed.
Deployment LoadDeploymentFile(const std::string& path);
Deployment LoadDeploymentText(const std::string& yaml, const std::string& source);

}  // namespace shipland::config
