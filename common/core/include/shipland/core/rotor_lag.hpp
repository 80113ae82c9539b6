// Rotor lag (docs/modelling.md M13): a small rotor's thrust and torques follow their command
// with a first-order lag, y' = (u - y) / tau, one time constant for the thrust and one per body
// axis for the torques (20-50 ms for a 2 kg quadrotor's rotors). Advanced exactly over a plant
// step with the command held: y <- u + (y - u) exp(-dt / tau), the plant given its mean over
// the step, u + (y - u) tau / dt (1 - exp(-dt / tau)). The first command is taken as
// already applied (no start-up transient); tau 0 is no lag on that axis.
#pragma once

#include "shipland/core/quadrotor.hpp"
#include "shipland/core/state_io.hpp"

namespace shipland::core {

struct RotorLagParams {
  double thrust_s = 0.03;                // tau of F_total
  Vec3 torque_s = Vec3::Constant(0.03);  // tau of [Mx, My, Mz]
};

class RotorLag {
 public:
  // Throws ParameterError for a negative or non-finite time constant.
  explicit RotorLag(const RotorLagParams& p);
  void Reset() { started_ = false; }
  // The thrust and torques applied over the next dt_s under command (their mean over the step:
  // the plant holds its input over a step), the lag's state advanced to the end of it.
  QuadrotorInput Step(const QuadrotorInput& command, double dt_s);
  const QuadrotorInput& applied() const { return applied_; }
  void Save(StateWriter& w) const;
  void Restore(StateReader& r);

 private:
  RotorLagParams p_;
  bool started_ = false;
  QuadrotorInput applied_;
};

}  // namespace shipland::core
