// The simulated vehicles: each model of (1)-(3) and (5)-(6) with its Section IV disturbances,
// advanced by fixed-step RK4. The disturbance terms are evaluated at every RK4 stage (they
// depend on time and state); the noise zeta is drawn every noise_period_steps steps and held.
#pragma once

#include <cstdint>
#include <optional>

#include "shipland/core/contact.hpp"
#include "shipland/core/disturbances.hpp"
#include "shipland/core/quadrotor.hpp"
#include "shipland/core/relative_model.hpp"
#include "shipland/core/vessel.hpp"
#include "shipland/core/wind.hpp"

namespace shipland::core {

class QuadrotorPlant {
 public:
  QuadrotorPlant(const QuadrotorParams& params, const QuadrotorDisturbanceParams& dist,
                 int noise_period_steps, std::uint64_t seed);

  // The air (docs/modelling.md M14): drag on the vehicle from its velocity relative to the air,
  // the air moving with the wind where there is one (drawn every noise period). Before Reset.
  void SetAir(const std::optional<WindParams>& wind, const std::optional<DragParams>& drag,
              double noise_dt_s);
  // A ship's airwake in the wind (M15), from the ship's track set by SetShip. Before Reset.
  void SetAirwake(const std::optional<AirwakeParams>& airwake, double noise_dt_s);
  // The ship as the wake and a wind over the deck need it: its newest sample, extrapolated as
  // the gear's deck is.
  void SetShip(const DeckTrack& ship) { ship_ = ship; }
  // Sets the state at t = 0, reseeds the noise and draws the first sample.
  void Reset(const QuadrotorState& x0);
  // The air's velocity in E at t_s and p_E: the wind (zero without one) and the ship's airwake.
  Vec3 AirVelocityE(double t_s, const Vec3& p_E) const;
  // The airwake's share f at t_s, p_E (0 without one, M15).
  double AirwakeShare(double t_s, const Vec3& p_E) const;
  // Advances from t over dt with the input held (zero-order hold).
  void Step(double t_s, double dt_s, const QuadrotorInput& input);
  // The same with the landing gear pressed against the deck (core/contact.hpp): its wrench
  // joins d_f, d_m at every stage. airborne false: the vehicle rests on the deck with its rotors
  // stopped, and the disturbances of (3), the air's on a flying vehicle, are not applied.
  void Step(double t_s, double dt_s, const QuadrotorInput& input, const GearContact& gear,
            const DeckTrack& deck, bool airborne);

  const QuadrotorState& state() const { return state_; }
  // The disturbance terms at time t for the current state and the noise held from now on.
  QuadrotorDisturbanceTerms DisturbanceAt(double t_s) const;
  const QuadrotorModel& model() const { return model_; }

 private:
  QuadrotorModel model_;
  QuadrotorDisturbanceParams dist_;
  int noise_period_steps_;
  std::uint64_t seed_;
  GaussianNoise noise_;
  double noise_stddev_;
  QuadrotorState state_;
  Vec3 zeta1_ = Vec3::Zero();
  Vec3 zeta2_ = Vec3::Zero();
  std::int64_t steps_ = 0;
  std::optional<WindField> wind_;
  std::optional<DragParams> drag_;
  std::optional<Airwake> airwake_;
  std::optional<DeckTrack> ship_;
  std::optional<ShipAir> ShipAt(double t_s) const;
  // The wind at t_s, without the wake (over_deck: with the ship's heading and velocity).
  Vec3 WindE(double t_s, const std::optional<ShipAir>& ship) const;
  // The noise's next draw, the airwake's turbulence with the relative wind at t_s.
  void DrawNoise(double t_s);
  // Section IV's d_f, d_m and the air's drag at a state x (Packed) and time t.
  QuadrotorDisturbanceTerms Disturbance(double t_s, const QuadrotorState::Packed& x) const;
};

class VesselPlant {
 public:
  VesselPlant(const VesselParams& params, const VesselDisturbanceParams& dist);

  void Reset(const VesselState& x0);
  void Step(double t_s, double dt_s);

  const VesselState& state() const { return state_; }
  VesselDisturbanceTerms DisturbanceAt(double t_s) const;
  // What the ship side publishes: its motion and nominal accelerations (docs/modelling.md M3).
  VesselKinematics Kinematics() const;
  const VesselModel& model() const { return model_; }

 private:
  VesselModel model_;
  VesselDisturbanceParams dist_;
  VesselState state_;
};

}  // namespace shipland::core
