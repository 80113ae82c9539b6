// Over the deck (docs/modelling.md L6): an outer horizontal loop that keeps the quadrotor over
// the landing point from the vessel's position, velocity and heading, and gives the paper's law
// its roll and pitch references, bounded in tilt and smoothed by a second-order filter that also
// gives their first two derivatives (L1: the law needs them). Part of the controller role.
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
  // The same from landing: (its point and horizontal) and gravity.
  OverDeck(const LandingSettings& landing, double gravity_mps2);
  void Reset();
  // One control step at t_s: the quadrotor's state and the vessel's (as the air side received
  // it). The first call sets the filter at its input (no jump at the start).
  void Update(double t_s, const core::QuadrotorState& x1, const core::VesselState& v2);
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
  LandingSettings landing_;
  double gravity_mps2_;
  bool started_ = false;
  double t_s_ = 0.0;
  double x_[2] = {0, 0}, xd_[2] = {0, 0}, xdd_[2] = {0, 0};
};

}  // namespace shipland::sim
