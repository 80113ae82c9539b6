// What one landing came to, for `shipland sweep`: a whole single-process run of a scenario
// (sim/simulator.hpp), judged as summary.json's "landing" judges it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "shipland/sim/roles.hpp"
#include "shipland/sim/scenario.hpp"

namespace shipland::sim {

struct LandingOutcome {
  bool success = false;  // touched down within landing.limits, the run finite and not diverged
  std::string failure;   // why not: "no touchdown", "sink_speed_mps 0.62 > 0.5", "diverged: ..."
  std::optional<TouchdownSample> touchdown;
  std::int64_t descents = 0, wave_offs = 0;
  double time_to_land_s = 0.0;             // touchdown time (0 without one)
  double saturated_fraction = 0.0;         // of the steps flown, any input clipped
  double thrust_saturated_fraction = 0.0;  // U1 clipped
  double flown_s = 0.0;                    // simulated time until the run stopped
};

// Runs s (its own seed) until the horizon, or settle_s after touchdown where that comes first.
// Throws what the simulator throws (core::ParameterError for a scenario it cannot run).
LandingOutcome FlyLanding(const Scenario& s, double settle_s = 1.0);

}  // namespace shipland::sim
