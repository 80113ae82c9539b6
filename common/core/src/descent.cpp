#include "shipland/core/descent.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "shipland/core/checks.hpp"

namespace shipland::core {

namespace {

constexpr double kPi = 3.14159265358979323846;

// A raised-cosine blend of the speed from v0 by dv over T, s seconds in (0 <= s <= T): the
// distance gone, the speed and the acceleration.
DescentPoint Blend(double z0, double v0, double dv, double T, double s) {
  const double w = kPi / T;
  DescentPoint p;
  p.z = z0 + v0 * s + 0.5 * dv * (s - std::sin(w * s) / w);
  p.z_dot = v0 + 0.5 * dv * (1.0 - std::cos(w * s));
  p.z_ddot = 0.5 * dv * w * std::sin(w * s);
  return p;
}

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.4g", v);
  return b;
}

}  // namespace

DescentProfile::DescentProfile(const DescentParams& p) : p_(p) {
  RequirePositive("landing.hold_height_m", p.hold_height_m);
  RequireNonNegative("landing.touchdown_height_m", p.touchdown_height_m);
  RequirePositive("landing.descent_speed_mps", p.descent_speed_mps);
  RequirePositive("landing.touchdown_speed_mps", p.touchdown_speed_mps);
  RequirePositive("landing.max_accel_mps2", p.max_accel_mps2);
  if (p.touchdown_speed_mps > p.descent_speed_mps) {
    throw ParameterError("landing.touchdown_speed_mps: " + Num(p.touchdown_speed_mps) +
                         " is not allowed: must be at most descent_speed_mps (" +
                         Num(p.descent_speed_mps) + ")");
  }
  const double vd = p.descent_speed_mps, vt = p.touchdown_speed_mps, a = p.max_accel_mps2;
  // Peak acceleration of a blend by dv over T is dv pi / (2 T): T from the bound.
  t_accel_ = kPi * vd / (2.0 * a);
  t_decel_ = kPi * (vd - vt) / (2.0 * a);
  const double d_accel = 0.5 * vd * t_accel_, d_decel = 0.5 * (vd + vt) * t_decel_;
  z_decel_start_ = p.touchdown_height_m + d_decel;
  z_cruise_start_ = p.hold_height_m - d_accel;
  const double cruise = z_cruise_start_ - z_decel_start_;
  if (cruise < 0.0) {
    throw ParameterError("landing.hold_height_m: " + Num(p.hold_height_m) +
                         " is not allowed: reaching descent_speed_mps and slowing to "
                         "touchdown_speed_mps at max_accel_mps2 takes " +
                         Num(d_accel + d_decel) + " m, so the hold must be at least " +
                         Num(p.touchdown_height_m + d_accel + d_decel) + " m");
  }
  t_cruise_end_ = t_accel_ + cruise / vd;
  t_touchdown_ = t_cruise_end_ + t_decel_;
}

DescentPoint DescentProfile::At(double tau) const {
  const double vd = p_.descent_speed_mps, vt = p_.touchdown_speed_mps;
  if (tau <= 0.0) return {p_.hold_height_m, 0.0, 0.0};
  if (tau < t_accel_) return Blend(p_.hold_height_m, 0.0, -vd, t_accel_, tau);
  if (tau < t_cruise_end_) return {z_cruise_start_ - vd * (tau - t_accel_), -vd, 0.0};
  // No slowing down (touchdown at the descent speed): t_touchdown_ is t_cruise_end_.
  if (tau < t_touchdown_) return Blend(z_decel_start_, -vd, vd - vt, t_decel_, tau - t_cruise_end_);
  return {p_.touchdown_height_m - vt * (tau - t_touchdown_), -vt, 0.0};
}

}  // namespace shipland::core
