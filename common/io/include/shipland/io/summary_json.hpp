// summary.json: the figures of merit of a run (see shipland::sim::Summary).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "shipland/sim/scenario.hpp"
#include "shipland/sim/summary.hpp"

namespace shipland::io {

struct RunInfo {
  std::string scenario_file;
  std::string mode;        // "sim", "lockstep", "realtime"
  double wall_time_s = 0;  // how long the run took on the host
};

nlohmann::json SummaryToJson(const sim::Summary& s, const sim::SummaryOptions& options,
                             const sim::Scenario& scenario, const RunInfo& info);
void WriteJsonFile(const std::string& path, const nlohmann::json& j);  // throws on failure
nlohmann::json ReadJsonFile(const std::string& path);                  // throws on failure

}  // namespace shipland::io
