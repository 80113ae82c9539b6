#include "shipland/core/wind.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "shipland/core/checks.hpp"
#include "shipland/core/lti.hpp"

namespace shipland::core {

namespace {
constexpr double kFt = 0.3048;

// The stationary covariance of x <- F x + noise(Q), by doubling.
Eigen::Matrix2d Stationary(const Eigen::Matrix2d& F, const Eigen::Matrix2d& Q) {
  Eigen::Matrix2d P = Q, A = F;
  for (int i = 0; i < 60; ++i) {
    P = P + A * P * A.transpose();
    A = A * A;
  }
  return P;
}

// (1 + sqrt(3) T s) / (1 + T s)^2 as x1' = x2, x2' = -x1 / T^2 - 2 x2 / T + noise, y = x1 +
// sqrt(3) T x2, discretised over dt; the output row scaled so that y's variance is sigma^2.
void SecondOrder(double T, double sigma, double dt, Eigen::Matrix2d& F, Eigen::Matrix2d& Q,
                 Eigen::Matrix2d& L, Eigen::Vector2d& c) {
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -1.0 / (T * T), -2.0 / T;
  Eigen::Matrix2d Qc = Eigen::Matrix2d::Zero();
  Qc(1, 1) = 1.0;
  DiscretiseLti<2>(A, Qc, dt, F, Q);
  L = Q.llt().matrixL();
  const Eigen::Vector2d row(1.0, std::sqrt(3.0) * T);
  const double var = row.dot(Stationary(F, Q) * row);
  c = var > 0.0 ? Eigen::Vector2d(row * (sigma / std::sqrt(var))) : Eigen::Vector2d::Zero();
}
}  // namespace

DrydenScales DrydenOf(const WindParams& p) {
  const double h_ft = p.height_m / kFt;
  const double k = 0.177 + 0.000823 * h_ft;
  DrydenScales s;
  s.sigma_w = 0.1 * p.speed_mps * p.intensity;
  s.sigma_u = s.sigma_v = s.sigma_w / std::pow(k, 0.4);
  s.L_w = h_ft * kFt;
  s.L_u = s.L_v = h_ft / std::pow(k, 1.2) * kFt;
  return s;
}

WindField::WindField(const WindParams& p, double dt_s)
    : p_(p), scales_(DrydenOf(p)), noise_(p.seed) {
  RequireNonNegative("disturbance.wind.speed_mps", p.speed_mps);
  RequireNonNegative("disturbance.wind.intensity", p.intensity);
  RequirePositive("disturbance.wind.height_m", p.height_m);
  RequirePositive("the wind's step", dt_s);
  const double V = std::max(p.speed_mps, 1.0);  // the frozen field's speed (1 m/s at least)
  const double Tu = scales_.L_u / V;
  fu_ = std::exp(-dt_s / Tu);
  qu_ = scales_.sigma_u * std::sqrt(1.0 - fu_ * fu_);
  SecondOrder(scales_.L_v / V, scales_.sigma_v, dt_s, Fv_, Qv_, Lv_, cv_);
  SecondOrder(scales_.L_w / V, scales_.sigma_w, dt_s, Fw_, Qw_, Lw_, cw_);
  Reset();
}

void WindField::Reset() {
  noise_.Seed(p_.seed);
  // Each filter starts in its stationary spread, so the turbulence has no start-up transient.
  xu_ = scales_.sigma_u * noise_.Next();
  const Eigen::Matrix2d Sv = Stationary(Fv_, Qv_), Sw = Stationary(Fw_, Qw_);
  const Eigen::Matrix2d Lsv = Sv.llt().matrixL(), Lsw = Sw.llt().matrixL();
  xv_ = Lsv * Eigen::Vector2d(noise_.Next(), noise_.Next());
  xw_ = Lsw * Eigen::Vector2d(noise_.Next(), noise_.Next());
  gust_ = Vec3(xu_, cv_.dot(xv_), cw_.dot(xw_));
}

void WindField::Advance() {
  xu_ = fu_ * xu_ + qu_ * noise_.Next();
  xv_ = Fv_ * xv_ + Lv_ * Eigen::Vector2d(noise_.Next(), noise_.Next());
  xw_ = Fw_ * xw_ + Lw_ * Eigen::Vector2d(noise_.Next(), noise_.Next());
  gust_ = Vec3(xu_, cv_.dot(xv_), cw_.dot(xw_));
}

Vec3 DiscreteGustE(const WindParams& p, double t_s) {
  if (p.gust_speed_mps == 0.0 || t_s <= p.gust_start_s) return Vec3::Zero();
  const double tau = t_s - p.gust_start_s;
  const double share =
      tau >= p.gust_rise_s ? 1.0 : 0.5 * (1.0 - std::cos(M_PI * tau / p.gust_rise_s));
  return -p.gust_speed_mps * share *
         Vec3(std::cos(p.gust_from_rad), std::sin(p.gust_from_rad), 0.0);
}

Vec3 WindField::VelocityE(double t_s, double frame_rad) const {
  // The wind blows toward from + pi: its unit vector along, the one across (left of it), up.
  const double c = -std::cos(p_.from_rad + frame_rad), s = -std::sin(p_.from_rad + frame_rad);
  const Vec3 along(c, s, 0.0), across(-s, c, 0.0);
  const Vec3 gust = DiscreteGustE(p_, t_s);
  const double cf = std::cos(frame_rad), sf = std::sin(frame_rad);
  return along * (p_.speed_mps + gust_.x()) + across * gust_.y() + Vec3(0.0, 0.0, gust_.z()) +
         Vec3(cf * gust.x() - sf * gust.y(), sf * gust.x() + cf * gust.y(), 0.0);
}

Airwake::Airwake(const AirwakeParams& p, double dt_s) : p_(p), dt_s_(dt_s), noise_(p.seed) {
  RequirePositive("disturbance.airwake.hangar_height_m", p.hangar_height_m);
  RequirePositive("disturbance.airwake.hangar_width_m", p.hangar_width_m);
  RequirePositive("disturbance.airwake.recovery_heights", p.recovery_heights);
  RequirePositive("disturbance.airwake.shear_heights", p.shear_heights);
  RequireNonNegative("disturbance.airwake.downwash", p.downwash);
  RequireNonNegative("disturbance.airwake.intensity", p.intensity);
  if (!(p.deficit >= 0.0 && p.deficit <= 1.0)) {
    throw ParameterError("disturbance.airwake.deficit must be within [0, 1]");
  }
  RequirePositive("the airwake's step", dt_s);
  Reset();
}

void Airwake::Reset() {
  noise_.Seed(p_.seed);
  n_ = noise_.Next3(1.0);  // started stationary
}

void Airwake::Advance(double wind_over_deck_mps) {
  const double T = p_.hangar_height_m / std::max(wind_over_deck_mps, 1.0);
  const double f = std::exp(-dt_s_ / T);
  n_ = f * n_ + noise_.Next3(std::sqrt(1.0 - f * f));
}

namespace {
// e(s, s0) of M15: 1 inside the wake's extent, a Gaussian fall over its shear layer beyond.
double Edge(double s, double s0, double shear) {
  const double out = std::abs(s) - s0;
  return out <= 0.0 ? 1.0 : std::exp(-(out / shear) * (out / shear));
}
}  // namespace

double Airwake::Share(const Vec3& p_E, const ShipAir& ship, const Vec3& air_E) const {
  const Vec3 W = air_E - ship.velocity_E;
  const double speed = std::hypot(W.x(), W.y());
  if (speed < 1e-9) return 0.0;
  const double c = std::cos(ship.psi_rad), s = std::sin(ship.psi_rad);
  // The face's centre in E (on the deck's plane at the reference point's height).
  const Vec3 face = ship.origin_E + Vec3(c * p_.hangar_x_m - s * p_.hangar_y_m,
                                         s * p_.hangar_x_m + c * p_.hangar_y_m, 0.0);
  const Vec3 d = p_E - face;
  const double H = p_.hangar_height_m;
  const double wx = W.x() / speed, wy = W.y() / speed;
  const double xi = (d.x() * wx + d.y() * wy) / H;
  if (xi <= 0.0) return 0.0;
  const double eta = (d.x() * wy - d.y() * wx) / H;
  const double zeta = d.z() / H;
  return (1.0 - std::exp(-xi / 0.05)) * std::exp(-xi / p_.recovery_heights) *
         Edge(eta, 0.5 * p_.hangar_width_m / H, p_.shear_heights) *
         Edge(zeta - 0.5, 0.5, p_.shear_heights);
}

Vec3 Airwake::VelocityE(const Vec3& p_E, const ShipAir& ship, const Vec3& air_E) const {
  const double f = Share(p_E, ship, air_E);
  if (f == 0.0) return Vec3::Zero();
  Vec3 W = air_E - ship.velocity_E;
  W.z() = 0.0;
  const double speed = W.norm();
  return -p_.deficit * f * W + Vec3(0.0, 0.0, -p_.downwash * f * speed) +
         p_.intensity * f * speed * n_;
}

QuadrotorDisturbanceTerms DragOf(const DragParams& p, const Vec3& eta_rad, const Vec3& V_B_mps,
                                 const Vec3& air_E_mps) {
  const Vec3 rel_B = BodyToEarth(eta_rad).transpose() * air_E_mps - V_B_mps;
  QuadrotorDisturbanceTerms d;
  d.d_f_N = 0.5 * p.air_density_kgpm3 * rel_B.norm() * p.cd_area_m2.cwiseProduct(rel_B);
  d.d_m_Nm = p.center_of_pressure_m.cross(d.d_f_N);
  return d;
}

}  // namespace shipland::core
