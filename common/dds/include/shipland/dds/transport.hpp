// Where a process's readers and writers live: a Fast DDS participant on a domain, or an
// in-process loopback bus (tests). The component runtime and the recorder make every endpoint
// through it, so the choice is made once.
#pragma once

#include <memory>
#include <string>

#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/loopback.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/topics.hpp"

namespace shipland::dds {

class Transport {
 public:
  // Joins domain with the participant profile of qos_file (throws DdsError).
  Transport(int domain, const std::string& qos_file,
            const std::string& profile = topics::kParticipantProfile)
      : participant_(std::make_unique<Participant>(domain, qos_file, profile)) {}
  // Binds to bus, which must outlive the transport.
  explicit Transport(LoopbackBus& bus) : bus_(&bus) {}

  // profile names the Fast DDS QoS profile; the loopback has no QoS.
  template <typename PubSubType, typename Sample = typename PubSubType::type>
  std::unique_ptr<SampleReader<Sample>> MakeReader(
      const std::string& topic, const std::string& profile, typename SampleReader<Sample>::Tap tap,
      Signal* signal = nullptr, std::unique_ptr<SampleGate<Sample>> gate = nullptr,
      double deadline_s = 0.0) {
    if (bus_ != nullptr) {
      return bus_->MakeReader<Sample>(topic, std::move(tap), signal, std::move(gate));
    }
    return std::make_unique<Reader<PubSubType>>(*participant_, topic, profile, std::move(tap),
                                                signal, std::move(gate), deadline_s);
  }
  template <typename PubSubType, typename Sample = typename PubSubType::type>
  std::unique_ptr<SampleWriter<Sample>> MakeWriter(const std::string& topic,
                                                   const std::string& profile,
                                                   double deadline_s = 0.0) {
    if (bus_ != nullptr) return bus_->MakeWriter<Sample>(topic);
    return std::make_unique<Writer<PubSubType>>(*participant_, topic, profile, deadline_s,
                                                instance_);
  }
  // Which instance of its component this process is (0, or 1 for a standby): in the stamp of
  // every per-step sample its writers write from now on.
  void set_instance(std::uint16_t instance) { instance_ = instance; }
  std::uint16_t instance() const { return instance_; }
  // The DDS participant, or nullptr on the loopback bus (for a reader of a foreign type).
  Participant* participant() const { return participant_.get(); }
  // "domain 42" or "the loopback bus", for messages.
  std::string Name() const {
    return participant_ ? "domain " + std::to_string(participant_->domain_id())
                        : std::string("the loopback bus");
  }

 private:
  std::unique_ptr<Participant> participant_;
  LoopbackBus* bus_ = nullptr;
  std::uint16_t instance_ = 0;
};

// What a process says of itself in its ComponentStatus.
// This machine's host name, or "unknown".
std::string HostName();
// User plus system CPU time of this process since it started (getrusage).
double ProcessCpuTimeS();

}  // namespace shipland::dds
