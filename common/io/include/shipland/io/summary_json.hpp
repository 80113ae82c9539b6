// summary.json: the figures of merit of a run (see shipland::sim::Summary).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "shipland/sim/roles.hpp"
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
// summary.json's "landing" (where the scenario has quadrotor.gear or landing:): whether and how
// the quadrotor touched down, against landing.limits; touchdown null where it never did; the
// descents begun and the wave-offs flown (sim::Summary's).
nlohmann::json LandingToJson(const sim::Scenario& scenario,
                             const std::optional<sim::TouchdownSample>& touchdown,
                             const sim::Summary& summary);
// The line a landing run ends with, from its "landing": landed or not, when, how hard, where,
// the deck's attitude and heave rate against each limit, and the wave-offs.
std::string LandingLine(const nlohmann::json& landing);
void WriteJsonFile(const std::string& path, const nlohmann::json& j);  // throws on failure
nlohmann::json ReadJsonFile(const std::string& path);                  // throws on failure

}  // namespace shipland::io
