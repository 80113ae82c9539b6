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
using sim::topology::kRoleState;
using sim::topology::kTouchdown;
using sim::topology::kVesselState;
using sim::topology::kVesselTruth;

inline constexpr const char* kParticipantProfile = "shipland.participant";
// The recorder's: the same, with 4 MiB socket receive buffers (the QoS file says why).
inline constexpr const char* kRecorderParticipantProfile = "shipland.recorder.participant";

// The QoS profile of a per-step endpoint in a timing mode, the one place that names them: a
// writer, a reader (components, the launch, inject, the bench), or the recorder's reader (in
// realtime it holds more of what arrives out of order).
// standby_run: the run has a standby (a lockstep writer keeps more for a killed reader).
// rejoin: a restarted process's reader (volatile in lockstep).
enum class StepEndpoint { kWriter, kReader, kRecorderReader, kRejoinReader };
inline std::string StepProfile(StepEndpoint e, sim::TimingMode mode, bool standby_run = false) {
  const std::string m = sim::ToString(mode);
  switch (e) {
    case StepEndpoint::kWriter:
      if (standby_run && mode == sim::TimingMode::kLockstep) {
        return "shipland.lockstep.standby.step.writer";
      }
      return "shipland." + m + ".step.writer";
    case StepEndpoint::kRecorderReader:
      if (mode == sim::TimingMode::kRealtime) return "shipland.recorder.realtime.step.reader";
      break;
    case StepEndpoint::kRejoinReader:
      if (mode == sim::TimingMode::kLockstep) return "shipland.lockstep.rejoin.step.reader";
      break;
    case StepEndpoint::kReader:
      break;
  }
  return "shipland." + m + ".step.reader";
}
// FaultEvent: reliable, every event kept and offered to a late joiner.
inline constexpr const char* kFaultWriterProfile = "shipland.lockstep.step.writer";
inline constexpr const char* kFaultReaderProfile = "shipland.lockstep.step.reader";
// Touchdown: the same as FaultEvent's.
inline constexpr const char* kTouchdownWriterProfile = kFaultWriterProfile;
inline constexpr const char* kTouchdownReaderProfile = kFaultReaderProfile;
// RoleState: reliable, each writer's newest kept for a late joiner (a rejoining process).
inline constexpr const char* kRoleStateWriterProfile = "shipland.role_state.writer";
inline constexpr const char* kRoleStateReaderProfile = "shipland.role_state.reader";
inline constexpr const char* kStatusWriterProfile = "shipland.status.writer";
inline constexpr const char* kStatusReaderProfile = "shipland.status.reader";
inline constexpr const char* kMonitorReaderProfile = "shipland.monitor.reader";

}  // namespace shipland::dds::topics
