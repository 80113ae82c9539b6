// The documents of DDS Security: the governance and the permissions of each identity, from
// the topology (who publishes and subscribes to what), and the identities themselves.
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
#include "shipland/dds/participant.hpp"
#include "shipland/sim/topology.hpp"

#include "security_internal.hpp"

namespace shipland::security {
namespace topo = sim::topology;
using namespace detail;

namespace detail {

std::string GovernanceFile(Mode m) {
  return std::string("governance_") + ToString(m) + ".p7s";
}
std::string XmlTime(std::time_t t) {
  return UtcTime(t, "%Y-%m-%dT%H:%M:%S");
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string DomainsXml(int domain, const std::string& indent) {
  if (domain < 0) {
    return indent + "<domains><id_range><min>0</min><max>232</max></id_range></domains>\n";
  }
  return indent + "<domains><id>" + std::to_string(domain) + "</id></domains>\n";
}

// The DDS Security governance: nobody unauthenticated, join access control, discovery and
// liveliness protected, every topic's submessages (the sample with its metadata) encrypted, or
// signed, with read and write access control. The payload is not protected a second time
// (data_protection_kind NONE): the submessage protection covers it already, and measured on the
// reference machine (`shipland bench --only pingpong --security`), one hop cost 2.2x the
// unsecured one with the submessage encrypted, 2.6x with payload and submessage both; payload
// SIGN does not decode in Fast DDS 2.9.1 ("Error decoding encoded payload").
std::string GovernanceXml(Mode mode, int domain) {
  const std::string kind = mode == Mode::kEncrypt ? "ENCRYPT" : "SIGN";
  std::string x =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
      "  <domain_access_rules>\n"
      "    <domain_rule>\n";
  x += DomainsXml(domain, "      ");
  x += "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>" +
       kind +
       "</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>" +
       kind +
       "</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
       "      <topic_access_rules>\n"
       "        <topic_rule>\n"
       "          <topic_expression>*</topic_expression>\n"
       "          <enable_discovery_protection>true</enable_discovery_protection>\n"
       "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
       "          <enable_read_access_control>true</enable_read_access_control>\n"
       "          <enable_write_access_control>true</enable_write_access_control>\n"
       "          <metadata_protection_kind>" +
       kind +
       "</metadata_protection_kind>\n"
       "          <data_protection_kind>NONE</data_protection_kind>\n"
       "        </topic_rule>\n"
       "      </topic_access_rules>\n"
       "    </domain_rule>\n"
       "  </domain_access_rules>\n"
       "</dds>\n";
  return x;
}

std::string TopicsXml(const char* what, const std::vector<std::string>& topics) {
  if (topics.empty()) return "";
  std::string x = "        <" + std::string(what) + ">\n          <topics>\n";
  // As the run names them on the wire: `shipland --ros2-names security init` for a run with
  // ROS 2 names (rt/shipland/...).
  for (const auto& t : topics) {
    x += "            <topic>" + XmlEscape(dds::WireTopicName(t)) + "</topic>\n";
  }
  return x + "          </topics>\n        </" + what + ">\n";
}

std::string PermissionsXml(const std::string& identity, const std::string& subject,
                           std::time_t not_before, std::time_t not_after, int domain) {
  const Grant g = GrantOf(identity);
  std::string x =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
      "  <permissions>\n"
      "    <grant name=\"" +
      identity +
      "\">\n"
      "      <subject_name>" +
      XmlEscape(subject) +
      "</subject_name>\n"
      "      <validity>\n"
      "        <not_before>" +
      XmlTime(not_before) +
      "</not_before>\n"
      "        <not_after>" +
      XmlTime(not_after) +
      "</not_after>\n"
      "      </validity>\n"
      "      <allow_rule>\n";
  x += DomainsXml(domain, "        ");
  x += TopicsXml("publish", g.publish);
  x += TopicsXml("subscribe", g.subscribe);
  x += "      </allow_rule>\n"
       "      <default>DENY</default>\n"
       "    </grant>\n"
       "  </permissions>\n"
       "</dds>\n";
  return x;
}

}  // namespace detail

std::vector<std::string> IdentityNames() {
  std::vector<std::string> names = topo::RoleNames();
  for (const char* n : {topo::kRecorder, topo::kMonitorTool, topo::kLaunchTool, topo::kBenchTool}) {
    names.emplace_back(n);
  }
  return names;
}

Grant GrantOf(const std::string& identity) {
  Grant g;
  const auto add = [](std::vector<std::string>& v, const std::string& t) {
    if (std::find(v.begin(), v.end(), t) == v.end()) v.push_back(t);
  };
  if (identity == topo::kRecorder) {
    // Everything there is to read; its only output is its own ComponentStatus.
    for (const auto& t : topo::Topics()) add(g.subscribe, t.name);
    add(g.subscribe, topo::kComponentStatus);
    add(g.subscribe, topo::kFaultEvent);
    add(g.subscribe, topo::kTouchdown);
    add(g.publish, topo::kComponentStatus);
  } else if (identity == topo::kMonitorTool) {
    add(g.subscribe, topo::kComponentStatus);
  } else if (identity == topo::kLaunchTool) {
    add(g.subscribe, topo::kComponentStatus);
    add(g.subscribe, topo::kLandingStatus);
    add(g.publish, topo::kFaultEvent);
  } else if (identity == topo::kBenchTool) {
    add(g.publish, kBenchPing);
    add(g.publish, kBenchPong);
    add(g.subscribe, kBenchPing);
    add(g.subscribe, kBenchPong);
  } else {
    topo::Role(identity);  // throws for an unknown name
    for (const auto& t : topo::OutputsOf(identity)) add(g.publish, t.name);
    add(g.publish, topo::kComponentStatus);
    if (identity == topo::kQuadrotorPlant) add(g.publish, topo::kTouchdown);
    for (const auto mode : {topo::Mode::kLockstep, topo::Mode::kRealtime}) {
      for (const auto& in : topo::InputsOf(identity, mode, nullptr)) add(g.subscribe, in.topic);
    }
  }
  return g;
}

Mode ModeFromString(const std::string& mode) {
  if (mode == "encrypt") return Mode::kEncrypt;
  if (mode == "sign") return Mode::kSign;
  throw SecurityError("security mode '" + mode + "': expected encrypt or sign");
}

const char* ToString(Mode mode) {
  return mode == Mode::kEncrypt ? "encrypt" : "sign";
}

}  // namespace shipland::security
