// The failovers of a recording, for the fault report (failovers.cpp).
#pragma once

#include <nlohmann/json.hpp>

#include "shipland/recording/reader.hpp"

namespace shipland::recording {

// Every failover: the readers' switches of one component's topics to one instance for one
// cause, as one event each (docs/standby.md, summary.json `failovers`); dt_s the control period.
nlohmann::json Failovers(const RecordingReader& rec, double dt_s);

}  // namespace shipland::recording
