#include "shipland/config/deployment.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <set>

#include "shipland/config/scenario_config.hpp"
#include "shipland/sim/topology.hpp"
#include "yaml_reader.hpp"

namespace shipland::config {

namespace {

const char* const kTransports[] = {"shm+udp", "udp"};

Transport ParseTransport(MapReader& r) {
  return r.OneOf("transport", {kTransports[0], kTransports[1]}) == kTransports[1]
             ? Transport::kUdp
             : Transport::kShmUdp;
}

DiscoveryConfig ParseDiscovery(MapReader d) {
  DiscoveryConfig out;
  out.kind = d.OneOf("kind", {"multicast", "server"}) == "server"
                 ? DiscoveryConfig::Kind::kServer
                 : DiscoveryConfig::Kind::kMulticast;
  if (out.kind == DiscoveryConfig::Kind::kServer) {
    out.server_host = d.Text("server_host");
    if (d.Has("server_port")) {
      const double port = d.Number("server_port", [](double v) {
        return v >= 1 && v <= 65535 && v == static_cast<int>(v) ? std::string()
                                                                : "must be a port, 1..65535";
      });
      out.server_port = static_cast<int>(port);
    }
    if (d.Has("start_server")) out.start_server = d.Bool("start_server");
  } else {
    // The server keys mean nothing for multicast, but a manifest may keep them for switching.
    for (const char* k : {"server_host", "server_port", "start_server"}) d.Has(k);
  }
  d.Finish();
  return out;
}

bool IsIPv4(const std::string& text) {
  in_addr a{};
  return inet_pton(AF_INET, text.c_str(), &a) == 1;
}

// security: DIR, or {dir, mode}; a relative dir is the manifest's.
SecurityConfig ParseSecurity(MapReader& top, const YAML::Node& root, const std::string& file) {
  SecurityConfig sec;
  if (root["security"].IsMap()) {
    MapReader r = top.Map("security");
    sec.dir = r.Text("dir");
    if (r.Has("mode")) {
      sec.mode =
          r.OneOf("mode", {"encrypt", "sign", "message-encrypt", "message-sign", "clear-steps"});
    }
    r.Finish();
  } else {
    sec.dir = top.Text("security");
  }
  if (!sec.dir.empty() && sec.dir[0] != '/' && file.find('/') != std::string::npos) {
    sec.dir = file.substr(0, file.rfind('/') + 1) + sec.dir;
  }
  return sec;
}

// One host's section over the manifest's defaults.
HostConfig ParseHost(MapReader& r, const HostConfig& defaults, const std::string& name) {
  HostConfig h = defaults;
  h.name = name;
  if (r.Has("address")) {
    h.address = r.Text("address");
    if (!IsIPv4(h.address)) {
      r.Fail(r.node()["address"], "address",
             "'" + h.address + "' is not allowed: must be an IPv4 address such as 10.0.0.2");
    }
  }
  if (r.Has("interface")) {
    h.interface_name = r.Text("interface");
    if (h.interface_name.size() > 15 ||
        h.interface_name.find_first_of("/ \t:") != std::string::npos) {
      r.Fail(r.node()["interface"], "interface",
             "'" + h.interface_name + "' is not allowed: must be a network interface name");
    }
  }
  if (r.Has("transport")) h.transport = ParseTransport(r);
  if (r.Has("discovery")) h.discovery = ParseDiscovery(r.Map("discovery"));
  if (r.Has("log_dir")) h.log_dir = r.Text("log_dir");
  r.Finish();
  return h;
}

void ParseHosts(MapReader& top, const HostConfig& defaults, const std::string& file,
                Deployment& d) {
  MapReader hosts = top.Map("hosts");
  for (auto it = hosts.node().begin(); it != hosts.node().end(); ++it) {
    const std::string name = it->first.as<std::string>();
    hosts.Has(name);
    for (const auto& h : d.hosts) {
      if (h.name == name) hosts.Fail(it->first, name, "the host is named twice");
    }
    // A host named with nothing under it (`local:`) keeps every default, like `local: {}`.
    const YAML::Node body = it->second.IsNull() ? YAML::Node(YAML::NodeType::Map) : it->second;
    MapReader r(body, hosts.KeyPath(name), file);
    d.hosts.push_back(ParseHost(r, defaults, name));
  }
  if (d.hosts.empty()) top.Fail(hosts.node(), "hosts", "name at least one host");
}

// components: each process (or NAME#standby) on a host of the manifest, every one somewhere.
void ParsePlacement(MapReader& top, Deployment& d) {
  MapReader placed = top.Map("components");
  const auto& known = DeployableProcesses();
  for (auto it = placed.node().begin(); it != placed.node().end(); ++it) {
    const std::string process = it->first.as<std::string>();
    placed.Has(process);
    // A standby (NAME#standby) may be placed on a host of its own (docs/standby.md).
    const auto [component, instance] = sim::topology::SplitInstanceName(process);
    const auto& capable = StandbyCapable();
    const bool standby =
        instance == 1 && std::find(capable.begin(), capable.end(), component) != capable.end();
    if (!standby && std::find(known.begin(), known.end(), process) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      for (const auto& c : capable) list += ", " + sim::topology::InstanceName(c, 1);
      placed.Fail(it->first, process, "unknown component; allowed: " + list);
    }
    if (d.placement.count(process)) {
      placed.Fail(it->first, process,
                  "assigned twice (to " + d.placement[process] + " and to " +
                      (it->second.IsScalar() ? it->second.Scalar() : "?") +
                      "): a component runs on one host");
    }
    const std::string host = it->second.IsScalar() ? it->second.Scalar() : "";
    if (d.FindHost(host) == nullptr) {
      placed.Fail(it->second, process,
                  "'" + (it->second.IsScalar() ? host : YAML::Dump(it->second)) +
                      "' is not a host of this manifest; hosts: " + d.HostNames());
    }
    d.placement[process] = host;
  }
  for (const auto& p : known) {
    if (p == "recorder") continue;
    if (!d.placement.count(p)) {
      placed.Fail(placed.node(), p, "not assigned to any host: every component runs somewhere");
    }
  }
  // The recorder, when not placed, runs beside the landing controller.
  if (!d.placement.count(sim::topology::kRecorder)) {
    d.placement[sim::topology::kRecorder] = d.placement[sim::topology::kLandingController];
  }
  placed.Finish();
}

// A discovery server is a host of the manifest with an address the others can reach.
void CheckDiscoveryServers(const Deployment& d, const std::string& file) {
  for (const auto& h : d.hosts) {
    if (h.discovery.kind != DiscoveryConfig::Kind::kServer) continue;
    const HostConfig* server = d.FindHost(h.discovery.server_host);
    if (server == nullptr) {
      throw ConfigError(file + ": discovery.server_host: '" + h.discovery.server_host +
                        "' is not a host of this manifest; hosts: " + d.HostNames());
    }
    if (server->address.empty()) {
      throw ConfigError(file + ": hosts." + server->name +
                        ": the discovery server's host needs an address: (the other hosts "
                        "connect to it)");
    }
  }
}

Deployment Parse(const YAML::Node& root, const std::string& file) {
  if (!root.IsDefined() || root.IsNull()) throw ConfigError(file + ": the file is empty");
  MapReader top(root, "", file);
  Deployment d;
  d.file = file;
  if (top.Has("domain")) {
    d.domain = static_cast<int>(top.Number("domain", [](double v) {
      return v >= 0 && v <= 232 && v == static_cast<int>(v) ? std::string()
                                                            : "must be a DDS domain id, 0..232";
    }));
  }
  if (top.Has("clocks")) {
    d.clocks_synchronised =
        top.OneOf("clocks", {"synchronised", "unsynchronised"}) == "synchronised";
  }
  if (top.Has("security")) d.security = ParseSecurity(top, root, file);
  if (top.Has("peer_timeout_s")) d.peer_timeout_s = top.Number("peer_timeout_s", Positive());
  HostConfig defaults;
  if (top.Has("transport")) defaults.transport = ParseTransport(top);
  if (top.Has("discovery")) defaults.discovery = ParseDiscovery(top.Map("discovery"));
  if (top.Has("log_dir")) defaults.log_dir = top.Text("log_dir");
  ParseHosts(top, defaults, file, d);
  ParsePlacement(top, d);
  top.Finish();
  CheckDiscoveryServers(d, file);
  return d;
}

}  // namespace

const std::vector<std::string>& DeployableProcesses() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> names = sim::topology::RoleNames();
    names.emplace_back(sim::topology::kRecorder);
    return names;
  }();
  return k;
}

const char* ToString(Transport t) {
  return kTransports[t == Transport::kUdp ? 1 : 0];
}

const HostConfig* Deployment::FindHost(const std::string& name) const {
  for (const auto& h : hosts) {
    if (h.name == name) return &h;
  }
  return nullptr;
}

std::vector<std::string> Deployment::On(const std::string& host) const {
  std::vector<std::string> out;
  for (const auto& p : DeployableProcesses()) {
    const auto it = placement.find(p);
    if (it != placement.end() && it->second == host) out.push_back(p);
  }
  for (const auto& c : StandbyCapable()) {
    const auto it = placement.find(sim::topology::InstanceName(c, 1));
    if (it != placement.end() && it->second == host) out.push_back(it->first);
  }
  return out;
}

std::vector<std::string> Deployment::PlacedStandbys() const {
  std::vector<std::string> out;
  for (const auto& c : StandbyCapable()) {
    if (placement.count(sim::topology::InstanceName(c, 1))) out.push_back(c);
  }
  return out;
}

std::string Deployment::HostNames() const {
  std::string out;
  for (const auto& h : hosts) out += (out.empty() ? "" : ", ") + h.name;
  return out;
}

Deployment LocalDeployment() {
  Deployment d;
  d.file = "(everything on this machine)";
  HostConfig h;
  h.name = "local";
  d.hosts.push_back(h);
  for (const auto& p : DeployableProcesses()) d.placement[p] = "local";
  return d;
}

Deployment LoadDeploymentFile(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path, "deployment manifest");
  try {
    return Parse(root, path);
  } catch (const YAML::Exception& e) {
    throw FromYaml(path, e);
  }
}

Deployment LoadDeploymentText(const std::string& yaml, const std::string& source) {
  const YAML::Node root = LoadYamlText(yaml, source);
  try {
    return Parse(root, source);
  } catch (const YAML::Exception& e) {
    throw FromYaml(source, e);
  }
}

}  // namespace shipland::config
