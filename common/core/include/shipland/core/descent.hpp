// Descent guidance (docs/modelling.md L1-L2): the relative altitude reference z_ed(t) of a
// landing, from a hold above the deck down through the touchdown height at a set speed, with
// its first two derivatives for the law (16)-(27). Its speed changes along raised-cosine
// blends, so the reference's acceleration is continuous and never above max_accel_mps2.
#pragma once

#include "shipland/core/types.hpp"

namespace shipland::core {

struct DescentParams {
  double hold_height_m = 3.0;        // z_ed while holding over the deck
  double touchdown_height_m = 0.2;   // z_e where the gear meets the deck
  double descent_speed_mps = 0.8;    // the fastest descent
  double touchdown_speed_mps = 0.3;  // the descent's speed through the touchdown height
  double max_accel_mps2 = 0.5;       // of the reference
};

// z_ed and its derivatives at one instant.
struct DescentPoint {
  double z = 0.0, z_dot = 0.0, z_ddot = 0.0;
};

class DescentProfile {
 public:
  // Throws ParameterError for a speed, height or acceleration that is not > 0, a touchdown
  // speed above the descent speed, a hold not above the touchdown height, or a hold too low to
  // reach the descent speed and slow down again (the message says the least height).
  explicit DescentProfile(const DescentParams& p);

  // tau seconds after the descent began (tau < 0: the hold). Past the touchdown height the
  // reference keeps going down at the touchdown speed.
  DescentPoint At(double tau_s) const;
  // When z_ed reaches the touchdown height.
  double TouchdownTime() const { return t_touchdown_; }
  const DescentParams& params() const { return p_; }

 private:
  DescentParams p_;
  double t_accel_ = 0.0, t_cruise_end_ = 0.0, t_decel_ = 0.0, t_touchdown_ = 0.0;
  double z_cruise_start_ = 0.0, z_decel_start_ = 0.0;
};

}  // namespace shipland::core
