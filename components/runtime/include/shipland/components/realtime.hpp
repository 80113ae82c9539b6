// Opt-in real-time scheduling of a component (scenario key realtime.components.<name>; see
// src/realtime.cpp and the README's "Real-time settings").
#pragma once

#include <string>
#include <vector>

#include "shipland/config/scenario_config.hpp"

namespace shipland::components {

// Applies c to the calling thread (policy, priority, CPU set; inherited by the threads it
// creates later) and to the process (memory). Returns what was refused, each naming its key
// (under `key`), the system's reason and what would allow it; *applied, where given, receives
// what took effect.
std::vector<std::string> ApplyRealtime(const std::string& key, const config::RealtimeSchedConfig& c,
                                       std::vector<std::string>* applied);

}  // namespace shipland::components
