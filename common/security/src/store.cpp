// Where the credentials live: the directory layout of `shipland security init`, its texts, the
// peers file, the policy, and a host's directory.
#include "shipland/security/security.hpp"

#include <arpa/inet.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "pki.hpp"
#include "shipland/sim/topology.hpp"

#include "security_internal.hpp"

namespace shipland::security {
namespace topo = sim::topology;
using namespace detail;

namespace detail {

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SecurityError(path + ": cannot read: " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out.flush()) throw SecurityError(path + ": cannot write");
}

std::string UtcTime(std::time_t t, const char* format) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}
// For people: "2027-12-15 12:00:00 UTC"; for a permissions document (in UTC).
std::string Date(std::time_t t) {
  return UtcTime(t, "%Y-%m-%d %H:%M:%S UTC");
}

void MakeDir(const fs::path& p, fs::perms mode) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) throw SecurityError(p.string() + ": cannot create: " + ec.message());
  fs::permissions(p, mode, ec);
}

void WritePeers(const fs::path& host_dir, const std::vector<std::string>& peers) {
  std::string text =
      "# The IPv4 addresses of the deployment's hosts: secured participants find each other by\n"
      "# unicast to these (one per line). Edit when a host's address changes.\n";
  for (const auto& p : peers.empty() ? std::vector<std::string>{"127.0.0.1"} : peers) {
    text += p + "\n";
  }
  WriteText((host_dir / "peers").string(), text);
}

// The addresses of DIR/peers. Throws SecurityError naming the file (and the line) when it is
// missing, when a line is not an IPv4 address, or when it names none: a secured participant
// finds its peers only through them, and would otherwise wait for nobody.
std::vector<std::string> ReadPeers(const fs::path& host_dir) {
  const std::string path = (host_dir / "peers").string();
  std::ifstream in(path);
  if (!in) {
    throw SecurityError(path + ": " + (errno == ENOENT ? "missing" : std::strerror(errno)) +
                        " (the hosts' IPv4 addresses, one per line, as shipland security init "
                        "writes it)");
  }
  std::vector<std::string> out;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    line.erase(0, line.find_first_not_of(" \t"));
    line.erase(line.find_last_not_of(" \t\r") + 1);
    if (line.empty()) continue;
    in_addr a{};
    if (inet_pton(AF_INET, line.c_str(), &a) != 1) {
      throw SecurityError(path + ":" + std::to_string(number) + ": '" + line +
                          "' is not an IPv4 address (one per line, e.g. 10.77.0.2)");
    }
    out.push_back(line);
  }
  if (out.empty()) {
    throw SecurityError(path +
                        ": names no address: a secured participant finds its peers only "
                        "through these (one IPv4 address per line, 127.0.0.1 on one host)");
  }
  return out;
}

void WritePolicy(const fs::path& path, const Policy& p, int days) {
  YAML::Emitter e;
  e << YAML::Comment("what `shipland security init` was asked; `security renew` reads it");
  e << YAML::BeginMap << YAML::Key << "domain" << YAML::Value << p.domain;
  e << YAML::Key << "days" << YAML::Value << days;
  e << YAML::Key << "hosts" << YAML::Value << YAML::BeginMap;
  for (const auto& [h, ids] : p.hosts) {
    e << YAML::Key << h << YAML::Value << YAML::Flow << ids;
  }
  e << YAML::EndMap << YAML::EndMap;
  WriteText(path.string(), std::string(e.c_str()) + "\n");
}

Policy ReadPolicy(const fs::path& path) {
  Policy p;
  try {
    const YAML::Node n = YAML::LoadFile(path.string());
    p.domain = n["domain"].as<int>();
    for (const auto& h : n["hosts"]) {
      p.hosts.emplace_back(h.first.as<std::string>(), h.second.as<std::vector<std::string>>());
    }
  } catch (const YAML::Exception& e) {
    throw SecurityError(path.string() + ": not the policy `shipland security init` writes (" +
                        e.what() + ")");
  }
  if (p.hosts.empty()) throw SecurityError(path.string() + ": names no host");
  return p;
}

}  // namespace detail

std::string HostDirectory(const std::string& dir, const std::string& host) {
  const fs::path d = fs::absolute(dir);
  if (fs::exists(d / kIdentityCa)) return d.lexically_normal().string();
  if (fs::exists(d / "hosts" / host / kIdentityCa)) return (d / "hosts" / host).string();
  std::vector<std::string> hosts;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(d / "hosts", ec)) {
    if (e.is_directory()) hosts.push_back(e.path().filename().string());
  }
  if (hosts.size() == 1 && fs::exists(d / "hosts" / hosts[0] / kIdentityCa)) {
    return (d / "hosts" / hosts[0]).string();
  }
  std::string list;
  for (const auto& h : hosts) list += (list.empty() ? "" : ", ") + h;
  throw SecurityError(d.string() + ": no " + kIdentityCa + " here and no hosts/" + host + "/" +
                      (list.empty() ? std::string(" (not made by `shipland security init`)")
                                    : " (its hosts: " + list + ")"));
}

}  // namespace shipland::security
