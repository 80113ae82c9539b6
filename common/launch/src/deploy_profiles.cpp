#include "shipland/launch/deploy_profiles.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <tinyxml2.h>

#include <stdexcept>
#include <string>

#include "shipland/dds/topics.hpp"

namespace shipland::launch {

namespace dds_topics = shipland::dds::topics;

namespace {

using tinyxml2::XMLElement;

XMLElement* Child(XMLElement* parent, const char* name) {
  XMLElement* e = parent->FirstChildElement(name);
  if (e == nullptr) e = parent->InsertNewChildElement(name);
  return e;
}

XMLElement* AddText(XMLElement* parent, const char* name, const std::string& text) {
  XMLElement* e = parent->InsertNewChildElement(name);
  e->SetText(text.c_str());
  return e;
}

}  // namespace

std::string HostAddress(const config::HostConfig& h) {
  if (!h.address.empty()) return h.address;
  if (h.interface_name.empty()) return "";
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) throw std::runtime_error("cannot list the network interfaces");
  std::string found;
  bool exists = false;
  for (ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_name == nullptr || h.interface_name != i->ifa_name) continue;
    exists = true;
    if (i->ifa_addr != nullptr && i->ifa_addr->sa_family == AF_INET) {
      char buf[INET_ADDRSTRLEN] = {0};
      inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr, buf, sizeof(buf));
      found = buf;
      break;
    }
  }
  freeifaddrs(list);
  if (found.empty()) {
    throw std::runtime_error("host " + h.name + ": interface '" + h.interface_name + "' " +
                             (exists ? "has no IPv4 address" : "does not exist on this machine"));
  }
  return found;
}

bool NeedsOwnProfiles(const config::HostConfig& h) {
  return h.transport == config::Transport::kShmUdp ||
         h.discovery.kind == config::DiscoveryConfig::Kind::kServer;
}

void WriteHostProfiles(const std::string& base_xml, const config::HostConfig& h,
                       const std::string& server_address, const std::string& out_xml) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(base_xml.c_str()) != tinyxml2::XML_SUCCESS) {
    throw std::runtime_error(base_xml + ": cannot read the QoS profiles: " + doc.ErrorStr());
  }
  XMLElement* dds = doc.FirstChildElement("dds");
  XMLElement* profiles = dds ? dds->FirstChildElement("profiles") : nullptr;
  if (profiles == nullptr) throw std::runtime_error(base_xml + ": no <dds><profiles>");
  const bool shm = h.transport == config::Transport::kShmUdp;
  if (shm) {
    // The project's profiles are UDP only: add the shared-memory transport (a 16 MiB segment:
    // with Fast DDS's 512 KiB a lockstep start was seen to overflow it and lose samples).
    XMLElement* descriptors = Child(profiles, "transport_descriptors");
    XMLElement* d = descriptors->InsertNewChildElement("transport_descriptor");
    AddText(d, "transport_id", "shipland_shm");
    AddText(d, "type", "SHM");
    AddText(d, "segment_size", "16777216");
  }
  bool participant_found = false;
  for (XMLElement* e = profiles->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    const char* name = e->Attribute("profile_name");
    if (tag == "participant" && name != nullptr &&
        (std::string(name) == dds_topics::kParticipantProfile ||
         std::string(name) == dds_topics::kRecorderParticipantProfile)) {
      participant_found = true;
      XMLElement* rtps = Child(e, "rtps");
      if (shm) {
        XMLElement* transports = Child(rtps, "userTransports");
        XMLElement* id = doc.NewElement("transport_id");
        id->SetText("shipland_shm");
        transports->InsertFirstChild(id);
      }
      if (h.discovery.kind == config::DiscoveryConfig::Kind::kServer) {
        XMLElement* dc = Child(Child(rtps, "builtin"), "discovery_config");
        XMLElement* protocol = doc.NewElement("discoveryProtocol");
        protocol->SetText("CLIENT");
        dc->InsertFirstChild(protocol);
        XMLElement* server =
            Child(dc, "discoveryServersList")->InsertNewChildElement("RemoteServer");
        server->SetAttribute("prefix", kDiscoveryServerPrefix);
        XMLElement* locator = server->InsertNewChildElement("metatrafficUnicastLocatorList")
                                  ->InsertNewChildElement("locator");
        XMLElement* v4 = locator->InsertNewChildElement("udpv4");
        AddText(v4, "address", server_address);
        AddText(v4, "port", std::to_string(h.discovery.server_port));
      }
    }
    // Data-sharing stays OFF also with shared memory: measured slower (ping-pong RTT p50 81 us
    // against 56 us over the shared-memory transport), it loses samples when a writer
    // overtakes a slow reader, and Fast DDS 2.9.1's listener can spin forever in a reader's
    // teardown (configs/qos/shipland_qos.xml).
  }
  if (!participant_found) {
    throw std::runtime_error(base_xml + ": no participant profile 'shipland.participant'");
  }
  doc.InsertAfterChild(
      doc.FirstChild(),
      doc.NewComment(
          (" written by shipland launch for host " + h.name + " (transport " +
           config::ToString(h.transport) + ", discovery " +
           (h.discovery.kind == config::DiscoveryConfig::Kind::kServer
                ? "server " + server_address + ":" + std::to_string(h.discovery.server_port)
                : std::string("multicast")) +
           ") from " + base_xml + " ")
              .c_str()));
  if (doc.SaveFile(out_xml.c_str()) != tinyxml2::XML_SUCCESS) {
    throw std::runtime_error(out_xml + ": cannot write the host's QoS profiles");
  }
}

}  // namespace shipland::launch
