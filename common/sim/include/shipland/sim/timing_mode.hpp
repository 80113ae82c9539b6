// The two timing modes of a run (docs/architecture.md): lockstep, where each step waits for the
// samples it needs, and realtime, on the steady clock. One enum for the scenario, the topology,
// the QoS profiles, the launch, the recorder and the components.
#pragma once

#include <optional>
#include <string>

namespace shipland::sim {

enum class TimingMode { kLockstep, kRealtime };
const char* ToString(TimingMode mode);  // "lockstep", "realtime"
// "lockstep" or "realtime"; nothing for anything else.
std::optional<TimingMode> TimingModeFromString(const std::string& text);

}  // namespace shipland::sim
