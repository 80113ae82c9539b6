// What each role is given of a scenario: its own parameters, held by value, so that a role
// refers to nothing outside itself (a role, and the Simulator that composes them, can be
// copied). Each is built from the whole scenario (sim/scenario.hpp, as config reads it from
// the YAML) by Of(), which checks the step settings every role derives its times from. Run
// settings (the standby, the restarts, the timing overrides) are no role's.
#pragma once

#include <cstdint>

#include "shipland/sim/scenario.hpp"

namespace shipland::sim {

// The step settings, checked (core::ParameterError otherwise), and what they derive.
const SimulationSettings& CheckedSteps(const SimulationSettings& s);
std::int64_t ControlSteps(const SimulationSettings& s);  // control steps in the horizon
int PlantStepsPerControlStep(const SimulationSettings& s);
int PlantStepsPerNoiseDraw(const SimulationSettings& s);

// vessel_motion: the vessel model with its disturbances, its deck in waves and its sensor.
struct VesselRoleParams {
  SimulationSettings sim;
  core::VesselParams vessel;
  core::VesselState vessel_initial;
  core::VesselDisturbanceParams vessel_disturbance;
  WaveVesselSettings waves;
  DeckSensorSettings sensor;
  static VesselRoleParams Of(const Scenario& s);
};

// quadrotor_plant: the vehicle with its disturbances and gear, its own hold when commands stop,
// and what a touchdown is judged by.
struct PlantRoleParams {
  SimulationSettings sim;
  core::QuadrotorParams quadrotor;
  core::QuadrotorState quadrotor_initial;  // as the file gives it
  // Over a deck in waves (vessel.waves) z1(0) is above the deck's heave at t = 0, by this much
  // more than the file's: the sea's random phase would otherwise start the quadrotor inside a
  // deck that happens to be high.
  double initial_deck_offset_m = 0.0;
  bool above_waves = false;
  core::QuadrotorDisturbanceParams quadrotor_disturbance;
  GearSettings gear;
  RotorLagSettings rotor_lag;
  DragSettings drag;
  WindSettings wind;
  AirwakeSettings airwake;                  // its hangar placed from the landing point
  double command_timeout_s = 0.1;           // failsafe.plant_command_timeout_s
  double point_x_m = 0.0, point_y_m = 0.0;  // landing.point_m
  TouchdownLimits limits;                   // landing.limits
  static PlantRoleParams Of(const Scenario& s);
};

// Whether the plant's air follows the ship (disturbance.airwake, or a wind over_deck), so that
// the plant reads the ship's samples for it (as for quadrotor.gear).
bool AirFollowsShip(const WindSettings& wind, const AirwakeSettings& airwake);

// vessel.estimator as the air side's roles run it: its step the control step, its latency and
// heave noise the sensor's (vessel.sensor, the heave noise at the sea's heave RMS) where the
// file gives no figures of its own.
DeckEstimatorSettings EstimatorOf(const Scenario& s);

// disturbance_observer: the observer (13) on the relative model, with its anti-windup.
struct ObserverRoleParams {
  SimulationSettings sim;
  core::QuadrotorParams quadrotor;
  core::ObserverParams observer;
  bool anti_windup = false;  // controller.anti_windup
  double command_timeout_s =
      0.1;  // failsafe.plant_command_timeout_s: how long its last state waits
  DeckEstimatorSettings estimator;  // vessel.estimator, completed by EstimatorOf
  static ObserverRoleParams Of(const Scenario& s);
};

// landing_controller: the law and its reference, the failsafe ladder, the landing, and the rate
// of its LandingStatus.
struct ControllerRoleParams {
  SimulationSettings sim;
  core::QuadrotorParams quadrotor;
  core::ControllerParams controller;
  core::Reference reference;
  FailsafeSettings failsafe;
  LandingSettings landing;
  double sensor_latency_s = 0.0;    // vessel.sensor's: how old a deck sample is when it arrives
  double status_rate_hz = 0.0;      // timing.status_rate_hz
  DeckEstimatorSettings estimator;  // vessel.estimator, completed by EstimatorOf
  static ControllerRoleParams Of(const Scenario& s);
};

}  // namespace shipland::sim
