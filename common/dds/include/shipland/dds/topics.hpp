// Topic names and QoS profile names, in one place.
#pragma once

#include <string>

namespace shipland::dds::topics {

inline constexpr const char* kVesselState = "shipland/vessel_state";
inline constexpr const char* kQuadrotorState = "shipland/quadrotor_state";
inline constexpr const char* kDisturbanceEstimate = "shipland/disturbance_estimate";
inline constexpr const char* kControlCommand = "shipland/control_command";
inline constexpr const char* kLandingStatus = "shipland/landing_status";
inline constexpr const char* kComponentStatus = "shipland/component_status";
// Simulation truth: only the recorder reads these.
inline constexpr const char* kVesselTruth = "shipland/truth/vessel";
inline constexpr const char* kQuadrotorTruth = "shipland/truth/quadrotor";

inline constexpr const char* kParticipantProfile = "shipland.participant";

// Per-step writer and reader profiles for a timing mode ("lockstep" or "realtime").
inline std::string StepWriterProfile(const std::string& mode) {
  return "shipland." + mode + ".step.writer";
}
inline std::string StepReaderProfile(const std::string& mode) {
  return "shipland." + mode + ".step.reader";
}
inline constexpr const char* kStatusWriterProfile = "shipland.status.writer";
inline constexpr const char* kStatusReaderProfile = "shipland.status.reader";
inline constexpr const char* kMonitorReaderProfile = "shipland.monitor.reader";

}  // namespace shipland::dds::topics
