// Over the deck (docs/modelling.md L6): an outer horizontal loop that keeps the quadrotor over
// the landing point from the vessel's position, velocity and heading, and gives the paper's law
// its roll and pitch references, bounded in tilt and smoothed by a second-order filter that also
// gives their first two derivatives (L1: the law needs them), with a disturbance observer on
// the horizontal force (L6a: wind, drag) fed back. Part of the controller role.
#pragma once

#include "shipland/core/quadrotor.hpp"
#include "shipland/core/state_io.hpp"
#include "shipland/core/vessel.hpp"
#include "shipland/sim/scenario.hpp"

namespace shipland::sim {

class OverDeck {
 public:
  // s.landing.horizontal must be on.
  explicit OverDeck(const Scenario& s);
  // The same from landing: (its point and horizontal) and the quadrotor (gravity; mass and
  // K_t for the observer).
  OverDeck(const LandingSettings& landing, const core::QuadrotorParams& quadrotor);
  void Reset();
  // One control step at t_s: the quadrotor's state and the vessel's (as the air side received
  // it). The first call sets the filter at its input (no jump at the start).
  // The observer first (L6a): the thrust over the step before is the last Applied one; on the
  // deck (gear contact, on_deck) it holds its estimate.
  void Update(double t_s, const core::QuadrotorState& x1, const core::VesselState& v2,
              bool on_deck = false);
  // The thrust along body z the step's command holds until the next Update.
  void Applied(double thrust_N) { thrust_N_ = thrust_N; }
  // The observer's estimate of the horizontal disturbance acceleration in E [x, y] (m/s^2),
  // zero with observer_gain_per_s 0.
  double disturbance_x() const { return dhat_[0]; }
  double disturbance_y() const { return dhat_[1]; }
  // The filtered roll and pitch references: [phi, theta] and their derivatives.
  double roll() const { return x_[0]; }
  double pitch() const { return x_[1]; }
  double roll_rate() const { return xd_[0]; }
  double pitch_rate() const { return xd_[1]; }
  double roll_acc() const { return xdd_[0]; }
  double pitch_acc() const { return xdd_[1]; }
  // The filter (sim/role_state.cpp).
  void Save(core::StateWriter& w) const;
  void Restore(core::StateReader& r);

 private:
  // The observer's step (L6a) from x1 at t_s.
  void Observe(double dt, const core::QuadrotorState& x1, bool on_deck);
  LandingSettings landing_;
  core::QuadrotorParams quadrotor_;
  bool started_ = false;
  double t_s_ = 0.0;
  double x_[2] = {0, 0}, xd_[2] = {0, 0}, xdd_[2] = {0, 0};
  // The observer: z of d_hat = z + L v; of the step before, the horizontal part of R e3 and of
  // R K_t V / m (the thrust's direction and the linear drag), and the thrust.
  double z_[2] = {0, 0}, dhat_[2] = {0, 0}, tilt_[2] = {0, 0}, damping_[2] = {0, 0};
  double thrust_N_ = 0.0;
};

}  // namespace shipland::sim
