// A DomainParticipant created from a named profile of a Fast DDS XML QoS file, with one
// publisher, one subscriber and the topics it has been asked for. Throws DdsError on the first
// failure; the destructor deletes what it created.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "shipland/dds/hardened_type.hpp"

namespace shipland::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The QoS file used when none is named: $SHIPLAND_QOS_FILE, else the project's, installed or in
// the source tree (shipland/resources/resources.hpp); throws DdsError when there is none.
std::string DefaultQosFile();

// Loads an XML profile file once per process (Fast DDS keeps profiles globally).
void LoadQosProfiles(const std::string& xml_file);

// Properties every participant this process creates afterwards gets on top of its profile's:
// the DDS Security plugins and credentials (shipland/security/security.hpp). Set once, before
// the first participant; empty (the default) is an unsecured participant.
//
// A secured participant also receives its discovery traffic on one socket (unicast, no
// multicast) and finds its peers through `peers` (IPv4 addresses, every participant id on each):
// Fast DDS 2.9.1's SecurityManager matches a newly discovered participant's handshake endpoints
// through one shared scratch proxy without a lock, so two participants discovered at once on two
// receive threads (the multicast and the unicast discovery sockets) sometimes left one of them
// unmatched for good ("Attempting to add existing reader, updating information"; that pair never
// authenticates: 5 of 45 secured lockstep launches on the 2-core reference machine; fixed
// upstream in 2.9.2, Fast DDS PR 3373). With one discovery socket there is one receive thread.
void SetParticipantProperties(std::vector<std::pair<std::string, std::string>> properties,
                              std::vector<std::string> peers = {});
bool ParticipantsSecured();

// ROS 2 names on the wire (--ros2-names), as rmw_fastrtps names them, so that `ros2 topic echo`
// finds a run (with ros2/shipland_msgs built): topic shipland/x as rt/shipland/x, type
// shipland::msg::T as shipland_msgs::msg::dds_::T_. Set once per process before its first
// participant; every process of a run must agree (the launch passes it on).
void UseRos2Names(bool on);
bool Ros2Names();
std::string WireTopicName(const std::string& topic);
std::string WireTypeName(const std::string& type);

// A participant from a loaded profile, with the properties above; nullptr when Fast DDS refuses
// it (its log says why).
eprosima::fastdds::dds::DomainParticipant* CreateParticipant(int domain_id,
                                                             const std::string& profile);

class Participant {
 public:
  Participant(int domain_id, const std::string& qos_file, const std::string& profile);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic of that name, with its type registered on first use.
  template <typename PubSubType>
  eprosima::fastdds::dds::Topic* GetTopic(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    eprosima::fastdds::dds::TypeSupport type(new HardenedType<PubSubType>());
    return CreateTopic(name, type);
  }

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  int domain_id() const { return domain_id_; }

 private:
  eprosima::fastdds::dds::Topic* CreateTopic(const std::string& name,
                                             eprosima::fastdds::dds::TypeSupport& type);

  int domain_id_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace shipland::dds
