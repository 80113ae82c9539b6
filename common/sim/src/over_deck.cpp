#include "shipland/sim/over_deck.hpp"

#include <algorithm>
#include <cmath>

namespace shipland::sim {

OverDeck::OverDeck(const Scenario& s) : OverDeck(s.landing, s.quadrotor) {}

OverDeck::OverDeck(const LandingSettings& landing, const core::QuadrotorParams& quadrotor)
    : landing_(landing), quadrotor_(quadrotor) {
  Reset();
}

void OverDeck::Reset() {
  started_ = false;
  t_s_ = 0.0;
  thrust_N_ = 0.0;
  for (int i = 0; i < 2; ++i) {
    x_[i] = xd_[i] = xdd_[i] = 0.0;
    z_[i] = dhat_[i] = tilt_[i] = damping_[i] = 0.0;
  }
}

void OverDeck::Observe(double dt, const core::QuadrotorState& x1, bool on_deck) {
  const double L = landing_.horizontal.observer_gain_per_s;
  if (L <= 0.0) return;
  const core::Mat3 R = core::BodyToEarth(x1.eta_rad);
  const core::Vec3 v = R * x1.V_B_mps;
  if (started_ && dt > 0.0 && !on_deck) {
    // z' = -L d_hat - L a_known (the form of (13)), Euler over the step with what held in it:
    // the step before's attitude and velocity and the thrust its command held.
    for (int i = 0; i < 2; ++i) {
      const double known = tilt_[i] * thrust_N_ / quadrotor_.mass_kg - damping_[i];
      z_[i] += dt * (-L * dhat_[i] - L * known);
      dhat_[i] = z_[i] + L * v[i];
    }
    // Bounded to what the tilt can answer (no wind-up past it).
    const double a_max = quadrotor_.gravity_mps2 * std::tan(landing_.horizontal.max_tilt_rad);
    const double a = std::hypot(dhat_[0], dhat_[1]);
    if (a > a_max) {
      for (double& d : dhat_) d *= a_max / a;
    }
  }
  // The estimate held (at the start: zero) whatever v is now.
  for (int i = 0; i < 2; ++i) z_[i] = dhat_[i] - L * v[i];
  const core::Vec3 tilt = R.col(2);
  const core::Vec3 damping = R * quadrotor_.Kt_Ns_per_m.cwiseProduct(x1.V_B_mps);
  for (int i = 0; i < 2; ++i) {
    tilt_[i] = tilt[i];
    damping_[i] = damping[i] / quadrotor_.mass_kg;
  }
}

void OverDeck::Update(double t_s, const core::QuadrotorState& x1, const core::VesselState& v2,
                      bool on_deck) {
  const HorizontalSettings& h = landing_.horizontal;
  const double g = quadrotor_.gravity_mps2;
  Observe(started_ ? t_s - t_s_ : 0.0, x1, on_deck);
  // The landing point and its velocity in E (the deck's roll and pitch move it by millimetres:
  // left out here), and its acceleration on a steady turn (centripetal).
  const double c = std::cos(v2.psi2_rad), sn = std::sin(v2.psi2_rad);
  const double ox = c * landing_.point_x_m - sn * landing_.point_y_m;
  const double oy = sn * landing_.point_x_m + c * landing_.point_y_m;
  const double px = v2.x2_m + ox, py = v2.y2_m + oy;
  const double vx = c * v2.u2_mps - sn * v2.v2_mps - v2.r2_radps * oy;
  const double vy = sn * v2.u2_mps + c * v2.v2_mps + v2.r2_radps * ox;
  const double ax_l = -v2.r2_radps * vy, ay_l = v2.r2_radps * vx;
  const core::Vec3 v1 = core::BodyToEarth(x1.eta_rad) * x1.V_B_mps;
  const double ex = x1.p_E_m.x() - px, ey = x1.p_E_m.y() - py;
  // A PD law on the horizontal error, the landing point's acceleration fed forward and the
  // observed disturbance taken off, bounded to the acceleration the largest tilt gives with the
  // altitude held.
  double ax = ax_l - h.position_gain_per_s2 * ex - h.velocity_gain_per_s * (v1.x() - vx) - dhat_[0];
  double ay = ay_l - h.position_gain_per_s2 * ey - h.velocity_gain_per_s * (v1.y() - vy) - dhat_[1];
  const double a_max = g * std::tan(h.max_tilt_rad), a = std::hypot(ax, ay);
  if (a > a_max) {
    ax *= a_max / a;
    ay *= a_max / a;
  }
  // In the quadrotor's heading frame, thrust along body z with the altitude held gives
  // [forward, left] = g [tan(theta), -tan(phi) / cos(theta)] (Z-Y-X angles).
  const double cp = std::cos(x1.eta_rad.z()), sp = std::sin(x1.eta_rad.z());
  const double fwd = cp * ax + sp * ay, left = -sp * ax + cp * ay;
  const double theta = std::atan(fwd / g);
  const double phi = std::atan(-left * std::cos(theta) / g);
  const double u[2] = {phi, theta};
  if (!started_) {
    started_ = true;
    t_s_ = t_s;
    for (int i = 0; i < 2; ++i) {
      x_[i] = u[i];
      xd_[i] = xdd_[i] = 0.0;
    }
    return;
  }
  // The filter x'' = w^2 (u - x) - 2 zeta w x' (critically damped), semi-implicit Euler over
  // the step: x'' is the derivative of x' and x' of x to the step's rounding.
  const double dt = t_s - t_s_, w = h.filter_radps;
  t_s_ = t_s;
  if (dt <= 0.0) return;
  for (int i = 0; i < 2; ++i) {
    xdd_[i] = w * w * (u[i] - x_[i]) - 2.0 * w * xd_[i];
    xd_[i] += dt * xdd_[i];
    x_[i] += dt * xd_[i];
  }
}

}  // namespace shipland::sim
