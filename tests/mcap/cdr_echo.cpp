// shipland_cdr_echo TYPE IN OUT: reads IN, a serialized sample (encapsulation header and CDR,
// as a DDS reader receives it) of shipland::msg::TYPE, decodes it with shipland's own type
// support and writes what shipland encodes of the decoded sample to OUT. For the ROS 2 message
// check (check_ros2_msgs.cjs): bytes a ROS 2 writer made decode in shipland, and shipland's come
// back to the same values in a ROS 2 reader. Exit 1 when IN does not decode, 2 for bad usage.
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "ShiplandTypesPubSubTypes.h"
#include "shipland/dds/hardened_type.hpp"

namespace msg = shipland::msg;
using Bytes = std::vector<unsigned char>;

namespace {

template <typename PubSubType>
bool Echo(const Bytes& in, Bytes* out) {
  shipland::dds::HardenedType<PubSubType> t;
  typename PubSubType::type sample;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(in.size()));
  std::copy(in.begin(), in.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(in.size());
  if (!t.deserialize(&payload, &sample)) return false;
  eprosima::fastrtps::rtps::SerializedPayload_t back(t.getSerializedSizeProvider(&sample)());
  if (!t.serialize(&sample, &back)) return false;
  out->assign(back.data, back.data + back.length);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const std::map<std::string, std::function<bool(const Bytes&, Bytes*)>> types = {
      {"StepStamp", Echo<msg::StepStampPubSubType>},
      {"VesselState", Echo<msg::VesselStatePubSubType>},
      {"VesselTruth", Echo<msg::VesselTruthPubSubType>},
      {"QuadrotorState", Echo<msg::QuadrotorStatePubSubType>},
      {"QuadrotorTruth", Echo<msg::QuadrotorTruthPubSubType>},
      {"DisturbanceEstimate", Echo<msg::DisturbanceEstimatePubSubType>},
      {"ControlCommand", Echo<msg::ControlCommandPubSubType>},
      {"LandingStatus", Echo<msg::LandingStatusPubSubType>},
      {"Touchdown", Echo<msg::TouchdownPubSubType>},
      {"InputStatus", Echo<msg::InputStatusPubSubType>},
      {"Figure", Echo<msg::FigurePubSubType>},
      {"FaultEvent", Echo<msg::FaultEventPubSubType>},
      {"OutputStatus", Echo<msg::OutputStatusPubSubType>},
      {"RoleState", Echo<msg::RoleStatePubSubType>},
      {"ComponentStatus", Echo<msg::ComponentStatusPubSubType>},
  };
  if (argc != 4 || types.count(argv[1]) == 0) {
    std::fprintf(stderr, "usage: shipland_cdr_echo TYPE IN OUT (TYPE a shipland::msg struct)\n");
    return 2;
  }
  std::ifstream f(argv[2], std::ios::binary);
  const Bytes in((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  Bytes out;
  if (!types.at(argv[1])(in, &out)) {
    std::fprintf(stderr, "%s: does not decode as shipland::msg::%s\n", argv[2], argv[1]);
    return 1;
  }
  std::ofstream(argv[3], std::ios::binary)
      .write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
  return 0;
}
