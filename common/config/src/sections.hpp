// The readers of the scenario's sections that live in files of their own (failsafe.cpp:
// `failsafe:` and `faults:`; realtime.cpp: `realtime:`; standby.cpp; vessel_sections.cpp;
// landing_sections.cpp), for the scenario reader and the fault schedule file.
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

// pi / 180.
inline constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
// True if a is a whole multiple of b, to round-off.
bool IsMultiple(double a, double b);
// `vessel:` (vessel_sections.cpp): its source, the hull and its start, its waves, its sensor.
void ReadVesselSource(MapReader m, const std::string& scenario_file, bool check_files,
                      sim::TimingMode mode, VesselSourceConfig& v);
void ReadVessel(MapReader m, core::VesselParams& p, core::VesselState& x0);
void ReadWaves(MapReader m, std::uint64_t default_seed, sim::WaveVesselSettings& w);
void ReadSensor(MapReader m, const sim::SimulationSettings& sim, sim::DeckSensorSettings& out);
void ReadEstimator(MapReader m, const sim::SimulationSettings& sim,
                   sim::DeckEstimatorSettings& out);
// vessel.estimator's defaults for the vessel's source (before the file's own keys).
void EstimatorDefaults(const VesselSourceConfig& src, bool sensor_on,
                       sim::DeckEstimatorSettings& est);
// The air and the rotors (air_sections.cpp): `quadrotor.rotor_lag`, `quadrotor.drag`,
// `disturbance.wind` (its seed simulation.seed + WindSettings::kWindSeedOffset unless given).
void ReadRotorLag(MapReader r, sim::RotorLagSettings& lag);
void ReadDrag(MapReader d, sim::DragSettings& drag);
void ReadWind(MapReader w, std::uint64_t default_seed, sim::WindSettings& out);
void ReadAirwake(MapReader a, std::uint64_t default_seed, sim::AirwakeSettings& out);
// The landing (landing_sections.cpp): `quadrotor.gear:`, `landing.window:`, `landing:`.
void ReadGear(MapReader m, sim::GearSettings& out);
void ReadWindow(MapReader w, const sim::SimulationSettings& sim, sim::LandingWindowSettings& out);
void ReadLanding(MapReader m, const sim::SimulationSettings& sim, sim::LandingSettings& out);

}  // namespace shipland::config
