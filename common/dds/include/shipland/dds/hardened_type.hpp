// The type support every shipland participant registers: fastddsgen's, except that a payload
// Fast CDR cannot read is refused (deserialize returns false) whatever it throws. The generated
// code catches only NotEnoughMemoryException; a malformed sample off the wire (a bad
// encapsulation, a string longer than its bound) threw BadParamException through the reader's
// take and ended the process (found by tests/fuzz/fuzz_samples.cpp).
#pragma once

#include <fastcdr/exceptions/Exception.h>

#include <exception>

namespace shipland::dds {

template <typename PubSubType>
class HardenedType final : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    } catch (const std::exception&) {
      return false;
    }
  }
};

}  // namespace shipland::dds
