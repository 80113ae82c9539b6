// QoS profile names, in one place, and the topic names.
#pragma once

#include <string>

#include "shipland/sim/topology.hpp"

namespace shipland::dds::topics {

// Topic names come from the topology (sim/topology.hpp), declared there once.
using sim::topology::kComponentStatus;
using sim::topology::kControlCommand;
using sim::topology::kDisturbanceEstimate;
using sim::topology::kFaultEvent;
using sim::topology::kLandingStatus;
using sim::topology::kQuadrotorState;
using sim::topology::kQuadrotorTruth;
using sim::topology::kVesselState;
using sim::topology::kVesselTruth;

inline constexpr const char* kParticipantProfile = "shipland.participant";
// The recorder's: the same, with 4 MiB socket receive buffers (the QoS file says why).
inline constexpr const char* kRecorderParticipantProfile = "shipland.recorder.participant";

// Per-step writer and reader profiles for a timing mode ("lockstep" or "realtime").
inline std::string StepWriterProfile(const std::string& mode) {
  return "shipland." + mode + ".step.writer";
}
inline std::string StepReaderProfile(const std::string& mode) {
  return "shipland." + mode + ".step.reader";
}
// The recorder's per-step readers: realtime ones hold more of what arrives out of order.
inline std::string RecorderStepReaderProfile(const std::string& mode) {
  return mode == "realtime" ? "shipland.recorder.realtime.step.reader" : StepReaderProfile(mode);
}
// FaultEvent: reliable, every event kept and offered to a late joiner.
inline constexpr const char* kFaultWriterProfile = "shipland.lockstep.step.writer";
inline constexpr const char* kFaultReaderProfile = "shipland.lockstep.step.reader";
inline constexpr const char* kStatusWriterProfile = "shipland.status.writer";
inline constexpr const char* kStatusReaderProfile = "shipland.status.reader";
inline constexpr const char* kMonitorReaderProfile = "shipland.monitor.reader";

}  // namespace shipland::dds::topics
