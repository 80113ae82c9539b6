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

void QuadrotorPlant::SetAirwake(const std::optional<AirwakeParams>& airwake, double noise_dt_s) {
  airwake_.reset();
  if (airwake) airwake_.emplace(*airwake, noise_dt_s);
}

std::optional<ShipAir> QuadrotorPlant::ShipAt(double t_s) const {
  if (!ship_) return std::nullopt;
  const DeckPose pose = ship_->At(t_s);
  // Rz(psi) Ry(theta) Rx(phi): R(1, 0) / R(0, 0) = tan(psi) whatever roll and pitch are.
  return ShipAir{pose.origin_E, std::atan2(pose.R(1, 0), pose.R(0, 0)), pose.velocity_E};
}

Vec3 QuadrotorPlant::WindE(double t_s, const std::optional<ShipAir>& ship) const {
  if (!wind_) return Vec3::Zero();
  if (!wind_->params().over_deck) return wind_->VelocityE(t_s);
  // Over the deck: in the ship's heading, moving with it (before its first sample, at rest).
  if (!ship) return wind_->VelocityE(t_s);
  Vec3 air = wind_->VelocityE(t_s, ship->psi_rad);
  air.x() += ship->velocity_E.x();
  air.y() += ship->velocity_E.y();
  return air;
}

Vec3 QuadrotorPlant::AirVelocityE(double t_s, const Vec3& p_E) const {
  const std::optional<ShipAir> ship = ShipAt(t_s);
  Vec3 air = WindE(t_s, ship);
  if (airwake_ && ship) air += airwake_->VelocityE(p_E, *ship, air);
  return air;
}

double QuadrotorPlant::AirwakeShare(double t_s, const Vec3& p_E) const {
  if (!airwake_ || !wind_) return 0.0;
  const auto ship = ShipAt(t_s);
  return ship ? airwake_->Share(p_E, *ship, WindE(t_s, ship)) : 0.0;
}

QuadrotorDisturbanceTerms QuadrotorPlant::Disturbance(double t,
                                                      const QuadrotorState::Packed& x) const {
  QuadrotorDisturbanceTerms d = EvalQuadrotorDisturbance(dist_, t, x.segment<3>(9), zeta1_, zeta2_);
  if (drag_) {
    const QuadrotorDisturbanceTerms a =
        DragOf(*drag_, x.segment<3>(3), x.segment<3>(6), AirVelocityE(t, x.segment<3>(0)));
    d.d_f_N += a.d_f_N;
    d.d_m_Nm += a.d_m_Nm;
  }
  return d;
}

void QuadrotorPlant::Reset(const QuadrotorState& x0) {
  state_ = x0;
  if (wind_) wind_->Reset();
  if (airwake_) airwake_->Reset();
  ship_.reset();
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
  DrawNoise(t + dt);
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
  DrawNoise(t + dt);
}

void QuadrotorPlant::DrawNoise(double t_s) {
  ++steps_;
  if (steps_ % noise_period_steps_ == 0) {
    zeta1_ = noise_.Next3(noise_stddev_);
    zeta2_ = noise_.Next3(noise_stddev_);
    if (wind_) wind_->Advance();
    if (airwake_ && wind_) {
      const auto ship = ShipAt(t_s);
      const Vec3 W = WindE(t_s, ship) - (ship ? ship->velocity_E : Vec3::Zero());
      airwake_->Advance(std::hypot(W.x(), W.y()));
    }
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
