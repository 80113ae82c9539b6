#include "shipland/core/plant.hpp"

#include <cmath>

#include "shipland/core/checks.hpp"
#include "shipland/core/rk4.hpp"

namespace shipland::core {

QuadrotorPlant::QuadrotorPlant(const QuadrotorParams& params,
                               const QuadrotorDisturbanceParams& dist, int noise_period_steps,
                               std::uint64_t seed)
    : model_(params),
      dist_(dist),
      noise_period_steps_(noise_period_steps),
      seed_(seed),
      noise_(seed),
      noise_stddev_(std::sqrt(dist.noise_variance)) {
  if (noise_period_steps < 1) {
    throw ParameterError("QuadrotorPlant noise period: " + std::to_string(noise_period_steps) +
                         " plant steps is not allowed: must be >= 1");
  }
  RequireFinite("QuadrotorDisturbanceParams.force_bias_N", dist.force_bias_N);
  RequireFinite("QuadrotorDisturbanceParams.force_sin_N", dist.force_sin_N);
  RequireFinite("QuadrotorDisturbanceParams.force_cos_N", dist.force_cos_N);
  RequireNonNegative("QuadrotorDisturbanceParams.omega0_radps", dist.omega0_radps);
  RequireFinite("QuadrotorDisturbanceParams.torque_linear", dist.torque_linear);
  RequireFinite("QuadrotorDisturbanceParams.torque_quadratic", dist.torque_quadratic);
  RequireNonNegative("QuadrotorDisturbanceParams.noise_variance", dist.noise_variance);
}

void QuadrotorPlant::Reset(const QuadrotorState& x0) {
  state_ = x0;
  noise_.Seed(seed_);
  steps_ = 0;
  zeta1_ = noise_.Next3(noise_stddev_);
  zeta2_ = noise_.Next3(noise_stddev_);
}

void QuadrotorPlant::Step(double t, double dt, const QuadrotorInput& input) {
  const auto rhs = [&](double tau, const QuadrotorState::Packed& x) {
    const QuadrotorDisturbanceTerms d =
        EvalQuadrotorDisturbance(dist_, tau, x.segment<3>(9), zeta1_, zeta2_);
    return model_.Derivative(x, input, d.d_f_N, d.d_m_Nm);
  };
  state_ = QuadrotorState::Unpack(Rk4Step(rhs, t, state_.Pack(), dt));
  DrawNoise();
}

void QuadrotorPlant::Step(double t, double dt, const QuadrotorInput& input, const GearContact& gear,
                          const DeckTrack& deck, bool airborne) {
  const auto rhs = [&](double tau, const QuadrotorState::Packed& x) {
    QuadrotorDisturbanceTerms d;
    if (airborne) d = EvalQuadrotorDisturbance(dist_, tau, x.segment<3>(9), zeta1_, zeta2_);
    const Wrench w = gear.At(x, deck.At(tau));
    return model_.Derivative(x, input, d.d_f_N + w.F_B_N, d.d_m_Nm + w.M_B_Nm);
  };
  state_ = QuadrotorState::Unpack(Rk4Step(rhs, t, state_.Pack(), dt));
  DrawNoise();
}

void QuadrotorPlant::DrawNoise() {
  ++steps_;
  if (steps_ % noise_period_steps_ == 0) {
    zeta1_ = noise_.Next3(noise_stddev_);
    zeta2_ = noise_.Next3(noise_stddev_);
  }
}

QuadrotorDisturbanceTerms QuadrotorPlant::DisturbanceAt(double t) const {
  return EvalQuadrotorDisturbance(dist_, t, state_.Omega_B_radps, zeta1_, zeta2_);
}

VesselPlant::VesselPlant(const VesselParams& params, const VesselDisturbanceParams& dist)
    : model_(params), dist_(dist) {
  RequireFinite("VesselDisturbanceParams.alpha", dist.alpha);
  RequirePositive("VesselDisturbanceParams.beta", dist.beta);
  RequireFinite("VesselDisturbanceParams.heave_amplitude_N", dist.heave_amplitude_N);
  RequireNonNegative("VesselDisturbanceParams.heave_frequency_radps", dist.heave_frequency_radps);
}

void VesselPlant::Reset(const VesselState& x0) {
  state_ = x0;
}

void VesselPlant::Step(double t, double dt) {
  const auto rhs = [&](double tau, const VesselState::Packed& x) {
    return model_.Derivative(x, EvalVesselDisturbance(dist_, tau, x[4], x[5], x[7]));
  };
  state_ = VesselState::Unpack(Rk4Step(rhs, t, state_.Pack(), dt));
}

VesselDisturbanceTerms VesselPlant::DisturbanceAt(double t) const {
  return EvalVesselDisturbance(dist_, t, state_.u2_mps, state_.v2_mps, state_.r2_radps);
}

VesselKinematics VesselPlant::Kinematics() const {
  return KinematicsOf(state_, model_.NominalAccel(state_));
}

}  // namespace shipland::core
