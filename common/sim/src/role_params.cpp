#include "shipland/sim/role_params.hpp"

#include <algorithm>
#include <cmath>

#include "shipland/core/checks.hpp"
#include "shipland/sim/role.hpp"

namespace shipland::sim {

namespace {
std::int64_t Ratio(double a, double b) {
  return static_cast<std::int64_t>(std::llround(a / b));
}
}  // namespace

std::int64_t ControlSteps(const SimulationSettings& s) {
  return Ratio(s.horizon_s, s.control_dt_s);
}
int PlantStepsPerControlStep(const SimulationSettings& s) {
  return static_cast<int>(Ratio(s.control_dt_s, s.plant_dt_s));
}
int PlantStepsPerNoiseDraw(const SimulationSettings& s) {
  return static_cast<int>(Ratio(s.noise_dt_s, s.plant_dt_s));
}

std::int64_t Scenario::ControlSteps() const {
  return sim::ControlSteps(sim);
}
int Scenario::PlantStepsPerControlStep() const {
  return sim::PlantStepsPerControlStep(sim);
}
int Scenario::PlantStepsPerNoiseDraw() const {
  return sim::PlantStepsPerNoiseDraw(sim);
}

const SimulationSettings& CheckedSteps(const SimulationSettings& s) {
  core::RequirePositive("sim.horizon_s", s.horizon_s);
  core::RequirePositive("sim.plant_dt_s", s.plant_dt_s);
  core::RequirePositive("sim.control_dt_s", s.control_dt_s);
  core::RequirePositive("sim.noise_dt_s", s.noise_dt_s);
  if (PlantStepsPerControlStep(s) < 1 || PlantStepsPerNoiseDraw(s) < 1 || ControlSteps(s) < 1) {
    throw core::ParameterError(
        "sim: control_dt_s and noise_dt_s must be whole multiples of plant_dt_s, and horizon_s "
        "at least one control step");
  }
  return s;
}

const Scenario& Checked(const Scenario& s) {
  CheckedSteps(s.sim);
  return s;
}

VesselRoleParams VesselRoleParams::Of(const Scenario& s) {
  return {CheckedSteps(s.sim), s.vessel, s.vessel_initial, s.vessel_disturbance, s.waves, s.sensor};
}

bool AirFollowsShip(const WindSettings& wind, const AirwakeSettings& airwake) {
  return airwake.on || (wind.on && wind.params.over_deck);
}

PlantRoleParams PlantRoleParams::Of(const Scenario& s) {
  PlantRoleParams p;
  p.sim = CheckedSteps(s.sim);
  p.quadrotor = s.quadrotor;
  p.quadrotor_initial = s.quadrotor_initial;
  p.above_waves = s.waves.on;
  if (s.waves.on) {
    p.initial_deck_offset_m =
        s.vessel_initial.z2_m + core::WaveDeck(s.waves.sea, s.waves.response).At(0.0).heave_m;
  }
  p.quadrotor_disturbance = s.quadrotor_disturbance;
  p.gear = s.gear;
  p.rotor_lag = s.rotor_lag;
  p.drag = s.drag;
  p.wind = s.wind;
  p.airwake = s.airwake;
  p.airwake.params.hangar_x_m = s.landing.point_x_m + s.airwake.hangar_ahead_m;
  p.airwake.params.hangar_y_m = s.landing.point_y_m;
  p.command_timeout_s = s.failsafe.plant_command_timeout_s;
  p.point_x_m = s.landing.point_x_m;
  p.point_y_m = s.landing.point_y_m;
  p.limits = s.landing.limits;
  return p;
}

DeckEstimatorSettings EstimatorOf(const Scenario& s) {
  DeckEstimatorSettings e = s.estimator;
  e.params.step_s = s.sim.control_dt_s;
  if (!s.sensor.on) return e;
  // What the ship's sensor is: its latency and noise, unless the file says otherwise.
  const core::DeckSensorParams& sensor = s.sensor.params;
  if (!e.latency_given) e.params.latency_s = sensor.latency_s;
  if (!e.heave_noise_given) {
    const double heave_rms =
        s.waves.on ? std::sqrt(core::WaveDeck(s.waves.sea, s.waves.response).HeaveVariance()) : 0.0;
    e.params.heave_noise_m = std::max(core::HeaveNoiseRms(sensor, heave_rms), 1e-6);
  }
  return e;
}

ObserverRoleParams ObserverRoleParams::Of(const Scenario& s) {
  return {CheckedSteps(s.sim),
          s.quadrotor,
          s.observer,
          s.anti_windup,
          s.failsafe.plant_command_timeout_s,
          EstimatorOf(s)};
}

ControllerRoleParams ControllerRoleParams::Of(const Scenario& s) {
  ControllerRoleParams p;
  p.sim = CheckedSteps(s.sim);
  p.quadrotor = s.quadrotor;
  p.controller = s.controller;
  p.reference = s.reference;
  p.failsafe = s.failsafe;
  p.landing = s.landing;
  p.estimator = EstimatorOf(s);
  // The deck window's samples are as old as the sensor's latency, unless the estimator has
  // brought them to the step already.
  p.sensor_latency_s = s.sensor.on && !p.estimator.on ? s.sensor.params.latency_s : 0.0;
  p.status_rate_hz = s.status_rate_hz;
  return p;
}

}  // namespace shipland::sim
