// Everything one run needs, as plain structs of the core's parameter types.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "shipland/core/contact.hpp"
#include "shipland/core/controller.hpp"
#include "shipland/core/deck_estimator.hpp"
#include "shipland/core/deck_predictor.hpp"
#include "shipland/core/deck_sensor.hpp"
#include "shipland/core/descent.hpp"
#include "shipland/core/disturbances.hpp"
#include "shipland/core/observer.hpp"
#include "shipland/core/quadrotor.hpp"
#include "shipland/core/rotor_lag.hpp"
#include "shipland/core/vessel.hpp"
#include "shipland/core/waves.hpp"
#include "shipland/core/wind.hpp"
#include "shipland/sim/failsafe.hpp"

namespace shipland::sim {

// The largest run a scenario may ask for: a run keeps one row per control step and topic (the
// recording, trajectory.csv), and 10^7 steps is 2.8 h at 1 kHz, a few GB of recording.
inline constexpr std::int64_t kMaxControlSteps = 10'000'000;
inline constexpr std::int64_t kMaxPlantSubsteps = 1000;  // plant steps per control step

// What the paper leaves open (docs/modelling.md M9).
struct SimulationSettings {
  double horizon_s = 60.0;
  double plant_dt_s = 0.001;    // RK4 step of both vehicles
  double control_dt_s = 0.001;  // observer and controller period; a multiple of plant_dt_s
  double noise_dt_s = 0.001;    // how often zeta is drawn; a multiple of plant_dt_s
  std::uint64_t seed = 1;
};

// vessel.waves: the deck's heave, roll and pitch from a sea (core/waves.hpp) in place of the
// paper's heave; surge, sway and yaw stay the paper's 4-DOF model. Off: the paper's vessel.
struct WaveVesselSettings {
  bool on = false;
  core::SeaParams sea;
  bool seed_given = false;  // else sea.seed follows simulation.seed (`shipland sim --seed`)
  core::ShipResponse response;
};

// vessel.sensor: what the air side receives of the deck is measured (core/deck_sensor.hpp),
// not the truth. Off: the truth, as the paper has it.
struct DeckSensorSettings {
  bool on = false;
  core::DeckSensorParams params;
  bool seed_given = false;  // else params.seed is simulation.seed + kSensorSeedOffset
  static constexpr std::uint64_t kSensorSeedOffset = 1000;
};

// vessel.estimator: the air side's deck-state estimator (core/deck_estimator.hpp) between the
// deck samples and everything that reads them (the relative model of observer and law, the
// deck window, the holds' deck bound). On by default wherever the deck comes measured
// (vessel.sensor, a replay whose source.noise is measured, a live topic); off for the paper's
// exact deck. Where the file does not give them, its latency and noise figures are the
// sensor's (vessel.sensor), else the source's latency and a typical unit's figures.
struct DeckEstimatorSettings {
  bool on = false;
  core::DeckEstimatorParams params;
  bool latency_given = false, heave_noise_given = false;
};

// quadrotor.rotor_lag: the thrust and torques follow the command with first-order lags
// (core/rotor_lag.hpp). Off: the paper's instant thrust.
struct RotorLagSettings {
  bool on = false;
  core::RotorLagParams params;
};

// disturbance.wind: a mean wind with Dryden turbulence at the quadrotor (core/wind.hpp); it acts
// through quadrotor.drag. Off: still air.
struct WindSettings {
  bool on = false;
  core::WindParams params;
  bool seed_given = false;  // else params.seed is simulation.seed + kWindSeedOffset
  static constexpr std::uint64_t kWindSeedOffset = 2000;
};
// disturbance.airwake: the ship's airwake in the wind (core/wind.hpp, docs/modelling.md M15),
// its hangar hangar_ahead_m forward of the landing point. Off: the wind is the same over the deck
// as anywhere.
struct AirwakeSettings {
  bool on = false;
  core::AirwakeParams params;  // hangar_x_m, hangar_y_m from the landing point (PlantRoleParams)
  double hangar_ahead_m = 10.0;
  bool seed_given = false;  // else params.seed is simulation.seed + kAirwakeSeedOffset
  static constexpr std::uint64_t kAirwakeSeedOffset = 3000;
};
// quadrotor.drag: the air's drag on the vehicle (core/wind.hpp). Off: the paper's friction
// K_t alone.
struct DragSettings {
  bool on = false;
  core::DragParams params;
};

// quadrotor.gear: the vehicle's landing gear touches the deck (core/contact.hpp); the plant then
// reads the vessel's state. Off: the paper's quadrotor, which has no gear and meets no deck.
struct GearSettings {
  bool on = false;
  core::GearParams params;
};

// What a touchdown must stay within to count as a landing (landing.limits): NATO STANAG 4154's
// deck figures, ArduCopter's land speed, the miss distance.
struct TouchdownLimits {
  double sink_speed_mps = 0.5;   // vertical closing speed with the deck
  double miss_distance_m = 0.5;  // horizontal distance from the landing point
  double deck_roll_rad = 2.5 * 3.14159265358979323846 / 180.0;
  double deck_pitch_rad = 1.5 * 3.14159265358979323846 / 180.0;
  double deck_heave_rate_mps = 1.0;
};

// landing.horizontal: the outer loop over the deck (sim/over_deck.hpp). Off: the paper's roll and
// pitch references (controller.e1d), nothing holds the quadrotor over the deck.
struct HorizontalSettings {
  bool on = false;
  double position_gain_per_s2 = 1.0;  // horizontal acceleration per metre off the landing point
  double velocity_gain_per_s = 2.0;   // per m/s of velocity relative to it (critically damped)
  double max_tilt_rad = 15.0 * 3.14159265358979323846 / 180.0;
  double filter_radps = 10.0;  // of the second-order filter on the roll and pitch references
  // The horizontal disturbance observer's bandwidth (docs/modelling.md L6a); 0: none.
  double observer_gain_per_s = 3.0;
};

// landing.window: the final descent waits for a forecast calm deck (sim/deck_window.hpp,
// docs/modelling.md L8). Off: the final descent follows the descent whatever the deck does.
struct LandingWindowSettings {
  bool on = false;
  core::DeckPredictorParams predictor{0.2, 20, 60.0, 1.0, 1e-12, 30.0};  // per channel
  double margin = 0.8;    // the final descent begins with the forecast, `sigmas` of its
  double sigmas = 1.0;    // standard errors larger, within this share of every limit
  double spread_s = 0.5;  // ... over the touchdown time +- spread_s
  double commit_s = 0.5;  // no wave-off on the forecast this close to the touchdown time
};

// landing: the relative altitude reference is a descent (core/descent.hpp) from a hold over the
// deck, begun at descent_start_s, in place of controller.e1d's constant z_ed. Off: the paper's
// constant reference.
struct LandingSettings {
  bool on = false;
  core::DescentParams descent;
  double descent_start_s = 5.0;
  // Below this relative altitude reference the descent is the final one (phase FINAL): a
  // failsafe there is a wave-off.
  double final_height_m = 1.0;
  // After a wave-off has climbed back to the hold, the next descent begins this much later.
  double retry_after_s = 5.0;
  double point_x_m = 0.0, point_y_m = 0.0;  // the landing point in B2 (from the vessel's origin)
  TouchdownLimits limits;
  HorizontalSettings horizontal;
  LandingWindowSettings window;
};

struct Scenario {
  SimulationSettings sim;
  core::QuadrotorParams quadrotor;
  core::QuadrotorState quadrotor_initial;
  core::QuadrotorDisturbanceParams quadrotor_disturbance;
  GearSettings gear;
  RotorLagSettings rotor_lag;
  DragSettings drag;
  WindSettings wind;
  AirwakeSettings airwake;
  core::VesselParams vessel;
  core::VesselState vessel_initial;
  core::VesselDisturbanceParams vessel_disturbance;
  WaveVesselSettings waves;
  DeckSensorSettings sensor;
  DeckEstimatorSettings estimator;
  LandingSettings landing;
  core::ControllerParams controller;
  core::ObserverParams observer;
  core::Reference reference;
  FailsafeSettings failsafe;  // what the components do on stale or refused inputs
  // controller.anti_windup: the observer integrates the command as applied (U, after (10)), not
  // as designed (U0), so that D_hat does not take up the saturation's deficit (docs/modelling.md
  // L7). Off: the paper's (13) with U0.
  bool anti_windup = false;
  // timing.status_rate_hz: in realtime the controller's LandingStatus at this rate on the
  // states' time (and at every change of flight mode or landing phase, and at the last step);
  // 0: with every command. Lockstep publishes one with every command.
  double status_rate_hz = 0.0;

  // A new simulation.seed, and the seeds that follow it (those the file does not give).
  void Reseed(std::uint64_t seed) {
    sim.seed = seed;
    if (!waves.seed_given) waves.sea.seed = seed;
    if (!sensor.seed_given) sensor.params.seed = seed + DeckSensorSettings::kSensorSeedOffset;
    if (!wind.seed_given) wind.params.seed = seed + WindSettings::kWindSeedOffset;
    if (!airwake.seed_given) airwake.params.seed = seed + AirwakeSettings::kAirwakeSeedOffset;
  }

  // Derived step counts (the settings are validated to be whole multiples).
  std::int64_t ControlSteps() const;  // number of control steps in the horizon
  int PlantStepsPerControlStep() const;
  int PlantStepsPerNoiseDraw() const;
};

}  // namespace shipland::sim
