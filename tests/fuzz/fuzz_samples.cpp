// Samples off the wire: the first byte picks a type, the rest is its CDR payload (with the
// encapsulation header). Whatever the bytes, deserialising either fails cleanly or gives a
// sample that the validation of every reader (CheckFields, the step gate) and the recorder's
// codecs handle without a fault.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "ShiplandTypesPubSubTypes.h"
#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/hardened_type.hpp"
#include "shipland/dds/validation.hpp"
#include "shipland/recording/codecs.hpp"

namespace sdds = shipland::dds;
namespace msg = shipland::msg;
namespace recording = shipland::recording;

namespace {

const shipland::sim::Scenario& Scenario() {
  static const shipland::sim::Scenario s;  // the defaults: the paper's settings
  return s;
}

template <typename PubSubType, typename Sample = typename PubSubType::type>
void Check(const std::uint8_t* data, std::size_t size, const recording::Codec<Sample>* codec) {
  if (size == 0) return;
  sdds::HardenedType<PubSubType> type;  // what every participant registers
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  Sample sample;
  if (!type.deserialize(&payload, &sample)) return;
  if constexpr (sdds::HasStamp<Sample>::value) {
    static auto gate = sdds::MakeStepGate<Sample>(
        "fuzz", Scenario(), shipland::sim::StandbySettings{}, sdds::StepRule::kRealtime);
    sdds::Received<Sample> r;
    r.sample = sample;
    r.receive_steady_ns = sdds::SteadyNowNs();
    r.writer[0] = size > 1 ? data[1] : 0;
    std::string field;
    (void)gate->Check(r, &field);
    (void)sdds::CheckFields(sample, sdds::ValidationLimits::Of(Scenario()));
  }
  if (codec != nullptr) {
    double sum = 0.0;
    for (const auto& f : codec->fields) sum += f.get(sample);
    (void)sum;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t* p = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 9) {
    case 0:
      Check<msg::VesselStatePubSubType>(p, n, &recording::VesselStateCodec());
      break;
    case 1:
      Check<msg::VesselTruthPubSubType>(p, n, &recording::VesselTruthCodec());
      break;
    case 2:
      Check<msg::QuadrotorStatePubSubType>(p, n, &recording::QuadrotorStateCodec());
      break;
    case 3:
      Check<msg::QuadrotorTruthPubSubType>(p, n, &recording::QuadrotorTruthCodec());
      break;
    case 4:
      Check<msg::DisturbanceEstimatePubSubType>(p, n, &recording::DisturbanceEstimateCodec());
      break;
    case 5:
      Check<msg::ControlCommandPubSubType>(p, n, &recording::ControlCommandCodec());
      break;
    case 6:
      Check<msg::LandingStatusPubSubType>(p, n, &recording::LandingStatusCodec());
      break;
    case 7:
      Check<msg::ComponentStatusPubSubType, msg::ComponentStatus>(p, n, nullptr);
      break;
    default:
      Check<msg::FaultEventPubSubType, msg::FaultEvent>(p, n, nullptr);
      break;
  }
  return 0;
}
