// The readers of the scenario's sections that live in files of their own (failsafe.cpp:
// `failsafe:` and `faults:`; realtime.cpp: `realtime:`), for the scenario reader and the fault
// schedule file.
#pragma once

#include <string>
#include <vector>

#include "shipland/config/scenario_config.hpp"
#include "yaml_reader.hpp"

namespace shipland::config {

// A number as the messages print it (shortest form).
std::string Format(double v);
// `failsafe:`: every key optional, an absent one keeps its default (sim/failsafe.hpp).
void ReadFailsafe(MapReader m, sim::FailsafeSettings& f);
// `faults:`: a list of faults, in time order.
std::vector<FaultSpec> ReadFaults(const YAML::Node& list, const std::string& file);
// `standby:` (standby.cpp): components, failover_s, startup_grace_s.
void ReadStandby(MapReader m, sim::StandbySettings& s);
// `realtime:` (realtime.cpp): on_refusal, and per component its scheduling settings.
void ReadRealtime(MapReader m, RealtimeConfig& r);

}  // namespace shipland::config
