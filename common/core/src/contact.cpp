#include "shipland/core/contact.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "shipland/core/checks.hpp"

namespace shipland::core {

DeckPose DeckTrack::At(double t_s) const {
  // Past kHoldAfterS the pose there is held, at rest. (Not At(t0_s + kHoldAfterS): for some t0_s
  // that sum less t0_s rounds to more than kHoldAfterS, and the call never ended.)
  const bool held = t_s - t0_s > kHoldAfterS;
  const double tau = held ? kHoldAfterS : t_s - t0_s;
  const double psi = psi2_rad + r2_radps * tau;
  const double phi = roll_rad + roll_rate_radps * tau;
  const double theta = pitch_rad + pitch_rate_radps * tau;
  const double cp = std::cos(psi), sp = std::sin(psi);
  DeckPose d;
  // Surge and sway in B2 at the heading of the moment: the heading turns at r2.
  const Vec3 v_E(cp * u2_mps - sp * v2_mps, sp * u2_mps + cp * v2_mps,
                 w2_mps + heave_acc_mps2 * tau);
  // Position: the horizontal velocity integrated along the turn (exact for constant u2, v2,
  // r2), the heave at constant acceleration.
  const double c0 = std::cos(psi2_rad), s0 = std::sin(psi2_rad);
  double dx, dy;
  if (std::abs(r2_radps * tau) > 1e-9) {
    const double a = (sp - s0) / r2_radps, b = (c0 - cp) / r2_radps;  // int cos, int sin
    dx = a * u2_mps - b * v2_mps;
    dy = b * u2_mps + a * v2_mps;
  } else {
    dx = (c0 * u2_mps - s0 * v2_mps) * tau;
    dy = (s0 * u2_mps + c0 * v2_mps) * tau;
  }
  d.origin_E = Vec3(x2_m + dx, y2_m + dy, z2_m + w2_mps * tau + 0.5 * heave_acc_mps2 * tau * tau);
  d.velocity_E = v_E;
  d.R = BodyToEarth(Vec3(phi, theta, psi));
  // Z-Y-X angles: omega = psi' e_z + Rz(psi) theta' e_y + Rz(psi) Ry(theta) phi' e_x.
  const double ct = std::cos(theta), st = std::sin(theta);
  d.omega_E = Vec3(0.0, 0.0, r2_radps) + pitch_rate_radps * Vec3(-sp, cp, 0.0) +
              roll_rate_radps * Vec3(cp * ct, sp * ct, -st);
  if (held) {
    d.velocity_E.setZero();
    d.omega_E.setZero();
  }
  return d;
}

double GearContact::FastestRate(const GearParams& g, const QuadrotorParams& q) {
  const double m = q.mass_kg;
  const double I_tilt = std::min(q.inertia_kgm2.x(), q.inertia_kgm2.y());
  const double a2 = g.half_span_m * g.half_span_m;
  // A damped oscillator's fastest root is at most the larger of sqrt(K/M) and C/M.
  const auto mode = [](double K, double C, double M) { return std::max(std::sqrt(K / M), C / M); };
  const double vertical = mode(4 * g.stiffness_N_per_m, 4 * g.damping_Ns_per_m, m);
  const double tilt = mode(4 * g.stiffness_N_per_m * a2, 4 * g.damping_Ns_per_m * a2, I_tilt);
  const double slide = 4 * g.friction_Ns_per_m / m;
  const double yaw = 4 * g.friction_Ns_per_m * 2 * a2 / q.inertia_kgm2.z();
  return std::max({vertical, tilt, slide, yaw});
}

GearContact::GearContact(const GearParams& gear, const QuadrotorParams& quad, double plant_dt_s)
    : p_(gear) {
  RequirePositive("GearParams.height_m", gear.height_m);
  RequirePositive("GearParams.half_span_m", gear.half_span_m);
  RequirePositive("GearParams.stiffness_N_per_m", gear.stiffness_N_per_m);
  RequirePositive("GearParams.damping_Ns_per_m", gear.damping_Ns_per_m);
  RequireNonNegative("GearParams.friction_Ns_per_m", gear.friction_Ns_per_m);
  RequireNonNegative("GearParams.friction_coefficient", gear.friction_coefficient);
  const double rate = FastestRate(gear, quad);
  if (rate * plant_dt_s > kMaxRateStep) {
    throw ParameterError(
        "GearParams.stiffness_N_per_m: the gear's fastest mode is " + std::to_string(rate) +
        " rad/s, which the plant step of " + std::to_string(plant_dt_s) +
        " s does not resolve: rate times step must be at most " + std::to_string(kMaxRateStep) +
        " (make the gear softer or less damped, or the plant step shorter)");
  }
}

Vec3 GearContact::Foot(int i) const {
  const double a = p_.half_span_m;
  return Vec3((i & 1) ? a : -a, (i & 2) ? a : -a, -p_.height_m);
}

Wrench GearContact::At(const QuadrotorState::Packed& x, const DeckPose& deck) const {
  const Vec3 p = x.segment<3>(0);
  const Mat3 R1 = BodyToEarth(Vec3(x.segment<3>(3)));
  const Vec3 V = x.segment<3>(6), Omega = x.segment<3>(9);
  const Vec3 n = deck.R.col(2);
  Wrench w;
  for (int i = 0; i < 4; ++i) {
    const Vec3 r = Foot(i);
    const Vec3 foot_E = p + R1 * r;
    const double depth = -deck.Height(foot_E);
    if (depth <= 0.0) continue;
    const Vec3 v_rel = R1 * (V + Omega.cross(r)) - deck.PointVelocity(foot_E);
    const double v_n = n.dot(v_rel);
    // Compressive only: the gear pushes, never pulls.
    const double f_n = std::max(0.0, p_.stiffness_N_per_m * depth - p_.damping_Ns_per_m * v_n);
    Vec3 f_t = -p_.friction_Ns_per_m * (v_rel - v_n * n);
    const double cap = p_.friction_coefficient * f_n, mag = f_t.norm();
    if (mag > cap) f_t *= cap / mag;
    const Vec3 F_B = R1.transpose() * (f_n * n + f_t);
    w.F_B_N += F_B;
    w.M_B_Nm += r.cross(F_B);
  }
  return w;
}

double GearContact::Clearance(const QuadrotorState& x, const DeckPose& deck) const {
  const Mat3 R1 = BodyToEarth(x.eta_rad);
  double lowest = deck.Height(x.p_E_m + R1 * Foot(0));
  for (int i = 1; i < 4; ++i) lowest = std::min(lowest, deck.Height(x.p_E_m + R1 * Foot(i)));
  return lowest;
}

}  // namespace shipland::core
