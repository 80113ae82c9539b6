#include "shipland/dds/participant.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/types/TypesBase.h>
#include <fastrtps/utils/IPLocator.h>
#include <atomic>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <set>

#include "ShiplandTypesTypeObject.h"
#include "shipland/resources/resources.hpp"

namespace shipland::dds {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastrtps::types::ReturnCode_t;

std::string DefaultQosFile() {
  if (const char* env = std::getenv("SHIPLAND_QOS_FILE")) return env;
  const resources::Resources& r = resources::Find();
  if (r.qos_file.empty()) {
    throw DdsError("no QoS profiles found: looked for " + resources::SearchedPlaces() +
                   "; install shipland or name a file with SHIPLAND_QOS_FILE or --qos");
  }
  return r.qos_file;
}

void LoadQosProfiles(const std::string& xml_file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(xml_file) != 0) return;
  if (DomainParticipantFactory::get_instance()->load_XML_profiles_file(xml_file) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(xml_file +
                   ": cannot load the Fast DDS XML QoS profiles (missing file or "
                   "invalid XML; Fast DDS logs the detail)");
  }
  loaded.insert(xml_file);
}

namespace {
std::vector<std::pair<std::string, std::string>>& Properties() {
  static std::vector<std::pair<std::string, std::string>> properties;
  return properties;
}
std::vector<std::string>& Peers() {
  static std::vector<std::string> peers;
  return peers;
}

// Every participant id a host may hold on one domain (Fast DDS's default is 4; a host runs the
// launch, the recorder, its components and a monitor).
constexpr std::uint32_t kPeerParticipantIds = 32;

eprosima::fastrtps::rtps::Locator_t Udpv4(const std::string& address) {
  eprosima::fastrtps::rtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  l.port = 0;  // filled in by Fast DDS: the well-known port(s) of the domain
  eprosima::fastrtps::rtps::IPLocator::setIPv4(l, address);
  return l;
}

// One discovery socket, unicast, and the peers as initial peers (see the header).
void OneDiscoverySocket(eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& builtin = qos.wire_protocol().builtin;
  if (builtin.discovery_config.discoveryProtocol !=
      eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE) {
    return;  // a discovery server's clients have their own locators
  }
  builtin.metatrafficMulticastLocatorList.clear();
  if (builtin.metatrafficUnicastLocatorList.empty()) {
    builtin.metatrafficUnicastLocatorList.push_back(Udpv4("0.0.0.0"));
  }
  if (builtin.initialPeersList.empty()) {
    for (const auto& p : Peers().empty() ? std::vector<std::string>{"127.0.0.1"} : Peers()) {
      builtin.initialPeersList.push_back(Udpv4(p));
    }
  }
  for (auto& t : qos.transport().user_transports) {
    if (auto udp =
            std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      udp->maxInitialPeersRange = kPeerParticipantIds;
    }
  }
}
}  // namespace

void SetParticipantProperties(std::vector<std::pair<std::string, std::string>> properties,
                              std::vector<std::string> peers) {
  Properties() = std::move(properties);
  Peers() = std::move(peers);
}

bool ParticipantsSecured() {
  return !Properties().empty();
}

namespace {
std::atomic<bool>& Ros2NamesFlag() {
  static std::atomic<bool> on{false};
  return on;
}
}  // namespace

void UseRos2Names(bool on) {
  Ros2NamesFlag().store(on);
}
bool Ros2Names() {
  return Ros2NamesFlag().load();
}

std::string WireTopicName(const std::string& topic) {
  // A ROS 2 topic (rt/...) is named so already.
  return Ros2Names() && topic.rfind("rt/", 0) != 0 ? "rt/" + topic : topic;
}

std::string WireTypeName(const std::string& type) {
  const std::string prefix = "shipland::msg::";
  if (!Ros2Names() || type.rfind(prefix, 0) != 0) return type;
  return "shipland_msgs::msg::dds_::" + type.substr(prefix.size()) + "_";
}

eprosima::fastdds::dds::DomainParticipant* CreateParticipant(int domain_id,
                                                             const std::string& profile) {
  auto* factory = DomainParticipantFactory::get_instance();
  if (Properties().empty()) return factory->create_participant_with_profile(domain_id, profile);
  eprosima::fastdds::dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    return nullptr;
  }
  for (const auto& [name, value] : Properties()) {
    qos.properties().properties().emplace_back(name, value);
  }
  OneDiscoverySocket(qos);
  return factory->create_participant(domain_id, qos);
}

Participant::Participant(int domain_id, const std::string& qos_file, const std::string& profile)
    : domain_id_(domain_id) {
  static std::once_flag types_once;
  std::call_once(types_once, [] { registerShiplandTypesTypes(); });  // type objects
  LoadQosProfiles(qos_file);
  auto* factory = DomainParticipantFactory::get_instance();
  participant_ = CreateParticipant(domain_id, profile);
  if (participant_ == nullptr) {
    throw DdsError(qos_file + ": cannot create a participant on domain " +
                   std::to_string(domain_id) + " from profile '" + profile + "'" +
                   (ParticipantsSecured() ? " with its security credentials (Fast DDS's log "
                                            "above says why)"
                                          : ""));
  }
  publisher_ = participant_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw DdsError("cannot create a publisher or subscriber on domain " +
                   std::to_string(domain_id));
  }
}

Participant::~Participant() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

eprosima::fastdds::dds::Topic* Participant::CreateTopic(const std::string& name,
                                                        eprosima::fastdds::dds::TypeSupport& type) {
  // Endpoints announce their type by name only, not with its TypeObject: Debian's Fast DDS 2.9
  // discovery server (fast-discovery-server) was seen to crash (SIGSEGV in
  // TypeObjectFactory::get_type_name) on the type objects of shipland's clients, and no
  // shipland process needs them (recordings carry the IDL text).
  type->auto_fill_type_object(false);
  type->auto_fill_type_information(false);
  const std::string wire_type = WireTypeName(type.get_type_name());
  if (wire_type != type.get_type_name()) type->setName(wire_type.c_str());
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    // Already registered by another topic of the same type is fine; anything else is not.
    if (participant_->find_type(type.get_type_name()).empty()) {
      throw DdsError("cannot register type " + type.get_type_name());
    }
  }
  auto* topic = participant_->create_topic(WireTopicName(name), type.get_type_name(),
                                           eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("cannot create topic " + name);
  topics_[name] = topic;
  return topic;
}

}  // namespace shipland::dds
