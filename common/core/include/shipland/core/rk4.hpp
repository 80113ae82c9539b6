// Classical fixed-step fourth-order Runge-Kutta on a fixed-size Eigen vector.
#pragma once

namespace shipland::core {

// Advances x by dt under dx/dt = f(t, x). State is any fixed-size Eigen vector type, so the
// stages live on the stack and a step allocates nothing.
template <typename State, typename Rhs>
State Rk4Step(const Rhs& f, double t, const State& x, double dt) {
  const double h2 = 0.5 * dt;
  const State k1 = f(t, x);
  const State k2 = f(t + h2, State(x + h2 * k1));
  const State k3 = f(t + h2, State(x + h2 * k2));
  const State k4 = f(t + dt, State(x + dt * k3));
  return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace shipland::core
