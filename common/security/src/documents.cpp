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

// One topic rule: who may read and write is always controlled, discovery and liveliness always
// protected; the sample's submessage as `metadata` says. The payload is not protected a second
// time (data_protection_kind NONE): the submessage or the message protection covers it, and
// payload SIGN does not decode in Fast DDS 2.9.1 ("Error decoding encoded payload").
std::string TopicRuleXml(const std::string& expression, const std::string& metadata) {
  return "        <topic_rule>\n"
         "          <topic_expression>" +
         XmlEscape(expression) +
         "</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>" +
         metadata +
         "</metadata_protection_kind>\n"
         "          <data_protection_kind>NONE</data_protection_kind>\n"
         "        </topic_rule>\n";
}

// The DDS Security governance of a mode (security.hpp): nobody unauthenticated, join access
// control, discovery and liveliness protected (signed in the sign modes, else encrypted), read and
// write access control on every topic; what protects the samples is the mode's. Measured on the
// reference machine (`shipland bench configs/paper.yaml --only realtime,pingpong --horizon 20
// --rounds 2 --security DIR
// --security-mode MODE`, one run a mode, each against the unsecured run of the same bench): the
// realtime QuadrotorState -> command latency p50 / p99 at 1 kHz and one hop's p50,
//   encrypt          654 / 2116 us against 314 / 826 (2.08x / 2.56x), hop 1.85x, 0 misses
//   sign             679 / 2108 us against 272 / 971 (2.50x / 2.17x), hop 2.03x, 0 misses
//   message-encrypt  483 / 1176 us against 266 / 770 (1.81x / 1.53x), hop 1.75x, 2 (2 unsecured)
//   message-sign     470 / 1424 us against 371 / 995 (1.27x / 1.43x), hop 1.21x, 0 misses
//   clear-steps      298 /  799 us against 265 / 690 (1.13x / 1.16x), 0 misses
// (the components' CPU: 1.5x unsecured with encrypt, 1.3x message-*, 1.0x clear-steps). The
// message modes pay one protection per RTPS message (a sample with its heartbeat and
// acknowledgements) instead of one per submessage.
std::string GovernanceXml(Mode mode, int domain) {
  const bool message = mode == Mode::kMessageEncrypt || mode == Mode::kMessageSign;
  const std::string rtps =
      mode == Mode::kMessageEncrypt ? "ENCRYPT" : (mode == Mode::kMessageSign ? "SIGN" : "NONE");
  std::string rules;
  if (mode == Mode::kClearSteps) {
    for (const auto& t : topo::Topics()) rules += TopicRuleXml(dds::WireTopicName(t.name), "NONE");
    for (const char* t : {kBenchPing, kBenchPong}) {
      rules += TopicRuleXml(dds::WireTopicName(t), "NONE");
    }
  }
  const std::string metadata = message ? "NONE" : (mode == Mode::kSign ? "SIGN" : "ENCRYPT");
  rules += TopicRuleXml("*", metadata);
  // The sign modes encrypt nothing: what crosses the link can be read, and nothing forged.
  const std::string discovery =
      mode == Mode::kSign || mode == Mode::kMessageSign ? "SIGN" : "ENCRYPT";
  std::string x =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
      "  <domain_access_rules>\n"
      "    <domain_rule>\n";
  x += DomainsXml(domain, "      ");
  x += "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>" +
       discovery +
       "</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>" +
       discovery +
       "</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>" +
       rtps +
       "</rtps_protection_kind>\n"
       "      <topic_access_rules>\n" +
       rules +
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

// The roles that may run a standby (docs/standby.md): each has an identity for it of its own.
bool HasStandbyIdentity(const std::string& role) {
  return role == topo::kVesselMotion || role == topo::kDisturbanceObserver ||
         role == topo::kLandingController;
}

std::vector<std::string> IdentityNames() {
  std::vector<std::string> names = topo::RoleNames();
  for (const auto& r : topo::RoleNames()) {
    if (HasStandbyIdentity(r)) names.push_back(topo::InstanceName(r, 1));
  }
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
    // A standby (NAME#standby) may do what its component does, under an identity of its own.
    const auto [role, instance] = topo::SplitInstanceName(identity);
    topo::Role(role);  // throws for an unknown name
    if (instance > 0 && !HasStandbyIdentity(role)) {
      throw std::invalid_argument(identity + ": " + role + " runs no standby");
    }
    for (const auto& t : topo::OutputsOf(role)) add(g.publish, t.name);
    add(g.publish, topo::kComponentStatus);
    if (role == topo::kQuadrotorPlant) add(g.publish, topo::kTouchdown);
    for (const auto mode : {topo::Mode::kLockstep, topo::Mode::kRealtime}) {
      for (const auto& in : topo::InputsOf(role, mode, nullptr)) add(g.subscribe, in.topic);
    }
    // Restart and rejoin: every instance offers its role's state, a restarted one takes it.
    if (HasStandbyIdentity(role)) {
      add(g.publish, topo::kRoleState);
      add(g.subscribe, topo::kRoleState);
    }
  }
  return g;
}

const std::vector<Mode>& Modes() {
  static const std::vector<Mode> modes = {Mode::kEncrypt, Mode::kSign, Mode::kMessageEncrypt,
                                          Mode::kMessageSign, Mode::kClearSteps};
  return modes;
}

std::vector<std::string> ModeNames() {
  std::vector<std::string> names;
  for (const Mode m : Modes()) names.emplace_back(ToString(m));
  return names;
}

Mode ModeFromString(const std::string& mode) {
  std::string names;
  for (const Mode m : Modes()) {
    if (mode == ToString(m)) return m;
    names += (names.empty() ? "" : ", ") + std::string(ToString(m));
  }
  throw SecurityError("security mode '" + mode + "': expected one of " + names);
}

const char* ToString(Mode mode) {
  switch (mode) {
    case Mode::kEncrypt:
      return "encrypt";
    case Mode::kSign:
      return "sign";
    case Mode::kMessageEncrypt:
      return "message-encrypt";
    case Mode::kMessageSign:
      return "message-sign";
    case Mode::kClearSteps:
      return "clear-steps";
  }
  return "encrypt";
}

}  // namespace shipland::security
