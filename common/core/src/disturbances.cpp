#include "shipland/core/disturbances.hpp"

#include <cmath>

namespace shipland::core {

double SignedPower(double x, double beta) {
  if (x == 0.0) return 0.0;
  const double m = std::pow(std::abs(x), beta);
  return x > 0.0 ? m : -m;
}

VesselDisturbanceTerms EvalVesselDisturbance(const VesselDisturbanceParams& p, double t, double u2,
                                             double v2, double r2) {
  VesselDisturbanceTerms d;
  d.d_tf.x() = p.alpha.x() * SignedPower(u2, p.beta.x());
  d.d_tf.y() = p.alpha.y() * SignedPower(v2, p.beta.y());
  d.d_tf.z() = -p.heave_amplitude_N * std::sin(p.heave_frequency_radps * t);
  d.d_t4 = p.alpha.z() * SignedPower(r2, p.beta.z());
  return d;
}

QuadrotorDisturbanceTerms EvalQuadrotorDisturbance(const QuadrotorDisturbanceParams& p, double t,
                                                   const Vec3& Omega, const Vec3& zeta1,
                                                   const Vec3& zeta2) {
  QuadrotorDisturbanceTerms d;
  const double s = std::sin(p.omega0_radps * t), c = std::cos(p.omega0_radps * t);
  d.d_f_N = p.force_bias_N + s * p.force_sin_N + c * p.force_cos_N + zeta1;
  const Vec3 damping = p.torque_linear + p.torque_quadratic.cwiseProduct(Omega.cwiseAbs());
  d.d_m_Nm = damping.cwiseProduct(Omega) + zeta2;
  return d;
}

void GaussianNoise::Seed(std::uint64_t seed) {
  engine_.seed(seed);
  has_spare_ = false;
  spare_ = 0.0;
}

double GaussianNoise::Uniform() {
  // 53 random bits, offset by half an ulp so that 0 is never returned.
  const std::uint64_t bits = engine_() >> 11;
  return (static_cast<double>(bits) + 0.5) * (1.0 / 9007199254740992.0);
}

double GaussianNoise::Next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = Uniform(), u2 = Uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 6.283185307179586476925 * u2;
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

Vec3 GaussianNoise::Next3(double stddev) {
  const double a = Next(), b = Next(), c = Next();
  return Vec3(a, b, c) * stddev;
}

}  // namespace shipland::core
