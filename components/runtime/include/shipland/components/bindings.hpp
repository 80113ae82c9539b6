// Each role (sim/roles.hpp) bound to its inputs and outputs through a Component, on DDS or on
// a loopback bus: each binding (components/<role>/binding.cpp) declares its role, inputs and
// outputs and hands the role to Component::Run, which drives it in either timing mode. A process's
// main only hands its command line to RunComponent with its binding; a test can run the four
// bindings in one process.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "shipland/components/component.hpp"

namespace shipland::components {

// Command-line overrides of the scenario's vessel.source (vessel_motion --replay ...).
struct ReplayOverrides {
  std::string file;
  std::optional<double> rate, start_s, end_s;
  std::string interpolation, end;
  std::string topic;  // MCAP: the topic to replay
};
void AddReplayOptions(CLI::App& app, ReplayOverrides& o);
// src with the overrides given applied.
config::VesselSourceConfig WithReplayOverrides(config::VesselSourceConfig src,
                                               const ReplayOverrides& o);

// Each returns the process's exit status: 0 when the run is complete or was asked to stop,
// 1 when a wait failed (each failure logged).
int BindVesselMotion(Component& c, const ReplayOverrides& overrides);
int BindQuadrotorPlant(Component& c);
int BindDisturbanceObserver(Component& c);
int BindLandingController(Component& c);

}  // namespace shipland::components
