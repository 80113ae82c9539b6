// The disturbance models of Section IV: d_tf, d_tm on the vessel and d_f, d_m on the
// quadrotor, with the noise zeta drawn from a seeded generator and held between draws
// (docs/modelling.md M8).
#pragma once

#include <cstdint>
#include <random>

#include "shipland/core/types.hpp"
#include "shipland/core/vessel.hpp"

namespace shipland::core {

struct VesselDisturbanceParams {
  Vec3 alpha = Vec3(2.44, 13.0, 0.5);  // alpha1..alpha3
  Vec3 beta = Vec3(1.51, 1.75, 1.59);  // beta1..beta3
  double heave_amplitude_N = 1.5;      // d_t3 = -A sin(w t)
  double heave_frequency_radps = 0.05;
};

struct QuadrotorDisturbanceParams {
  // d_f = bias + sin_amp sin(omega0 t) + cos_amp cos(omega0 t) + zeta1, body frame, N
  Vec3 force_bias_N = Vec3(0.06, 0.07, 0.04);
  Vec3 force_sin_N = Vec3(-0.04, 0.05, -0.03);
  Vec3 force_cos_N = Vec3(0.05, -0.04, 0.03);
  double omega0_radps = 0.02;
  // d_m = diag(lin + quad |Omega|) Omega + zeta2: [d1 d3 d5] and [d2 d4 d6], Nm s/rad
  Vec3 torque_linear = Vec3::Constant(0.1);
  Vec3 torque_quadratic = Vec3::Constant(0.15);
  double noise_variance = 0.01;  // of each component of zeta1 and zeta2
};

// sgn(x) |x|^beta; docs/modelling.md M4 applies it to all three vessel terms.
double SignedPower(double x, double beta);

// d_tf and d_tm of Section IV at time t and vessel velocities (u2, v2, r2).
VesselDisturbanceTerms EvalVesselDisturbance(const VesselDisturbanceParams& p, double t_s,
                                             double u2_mps, double v2_mps, double r2_radps);

struct QuadrotorDisturbanceTerms {
  Vec3 d_f_N = Vec3::Zero();
  Vec3 d_m_Nm = Vec3::Zero();
};

// d_f and d_m of Section IV at time t and body rates Omega, with the held noise samples.
QuadrotorDisturbanceTerms EvalQuadrotorDisturbance(const QuadrotorDisturbanceParams& p, double t_s,
                                                   const Vec3& Omega_B_radps, const Vec3& zeta1,
                                                   const Vec3& zeta2);

// Normally distributed samples from a seeded 64-bit Mersenne Twister. The transform from
// the generator's integers to normals is written out here (Box-Muller) rather than taken
// from std::normal_distribution, whose algorithm differs between standard libraries: the
// same seed gives the same samples with any compiler.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) : engine_(seed) {}
  void Seed(std::uint64_t seed);
  double Next();  // N(0, 1)
  Vec3 Next3(double stddev);

 private:
  double Uniform();  // in (0, 1)
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace shipland::core
