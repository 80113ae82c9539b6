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

void QuadrotorPlant::SetAir(const std::optional<WindParams>& wind,
                            const std::optional<DragParams>& drag, double noise_dt_s) {
  wind_.reset();
  if (wind) wind_.emplace(*wind, noise_dt_s);
  drag_ = drag;
  if (drag_) {
    RequireNonNegative("quadrotor.drag.cd_area_m2", drag_->cd_area_m2);
    RequirePositive("quadrotor.drag.air_density_kgpm3", drag_->air_density_kgpm3);
  }
}

QuadrotorDisturbanceTerms QuadrotorPlant::Disturbance(double t,
                                                      const QuadrotorState::Packed& x) const {
  QuadrotorDisturbanceTerms d = EvalQuadrotorDisturbance(dist_, t, x.segment<3>(9), zeta1_, zeta2_);
  if (drag_) {
    const QuadrotorDisturbanceTerms a =
        DragOf(*drag_, x.segment<3>(3), x.segment<3>(6), AirVelocityE());
    d.d_f_N += a.d_f_N;
    d.d_m_Nm += a.d_m_Nm;
  }
  return d;
}

void QuadrotorPlant::Reset(const QuadrotorState& x0) {
  state_ = x0;
  if (wind_) wind_->Reset();
  noise_.Seed(seed_);
  steps_ = 0;
  zeta1_ = noise_.Next3(noise_stddev_);
  zeta2_ = noise_.Next3(noise_stddev_);
}

void QuadrotorPlant::Step(double t, double dt, const QuadrotorInput& input) {
  const auto rhs = [&](double tau, const QuadrotorState::Packed& x) {
    const QuadrotorDisturbanceTerms d = Disturbance(tau, x);
    return model_.Derivative(x, input, d.d_f_N, d.d_m_Nm);
  };
  state_ = QuadrotorState::Unpack(Rk4Step(rhs, t, state_.Pack(), dt));
  DrawNoise();
}

void QuadrotorPlant::Step(double t, double dt, const QuadrotorInput& input, const GearContact& gear,
                          const DeckTrack& deck, bool airborne) {
  const auto rhs = [&](double tau, const QuadrotorState::Packed& x) {
    QuadrotorDisturbanceTerms d;
    if (airborne) d = Disturbance(tau, x);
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
    if (wind_) wind_->Advance();
  }
}

QuadrotorDisturbanceTerms QuadrotorPlant::DisturbanceAt(double t) const {
  return Disturbance(t, state_.Pack());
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
