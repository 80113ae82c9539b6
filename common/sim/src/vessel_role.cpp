#include "shipland/sim/vessel_role.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>

#include "shipland/core/checks.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::sim {

VesselMotionRole::VesselMotionRole(const Scenario& s, const VesselStream* stream)
    : VesselMotionRole(VesselRoleParams::Of(s), stream) {}

VesselMotionRole::VesselMotionRole(VesselRoleParams params, const VesselStream* stream)
    : p_(std::move(params)), stream_(stream), plant_(p_.vessel, p_.vessel_disturbance) {
  const VesselRoleParams& s = p_;
  if (s.waves.on && stream == nullptr) waves_.emplace(s.waves.sea, s.waves.response);
  if (s.sensor.on && stream == nullptr) {
    const core::DeckSensorParams& p = s.sensor.params;
    sensor_ = true;
    sensor_period_ =
        std::max<std::int64_t>(1, std::llround(1.0 / (p.rate_hz * s.sim.control_dt_s)));
    sensor_latency_ = std::llround(p.latency_s / s.sim.control_dt_s);
    heave_noise_rms_m_ = core::HeaveNoiseRms(p, waves_ ? std::sqrt(waves_->HeaveVariance()) : 0.0);
    history_.resize(static_cast<std::size_t>(sensor_period_ + sensor_latency_ + 1));
  }
  Reset();
}

void VesselMotionRole::Reset() {
  plant_.Reset(p_.vessel_initial);
  for (auto& h : history_) h.k = -1;
  last_truth_.k = -1;
  last_k_ = -1;
}

std::optional<VesselSample> VesselMotionRole::Output(std::int64_t k) const {
  const double t = StepTime(p_.sim, k);
  if (stream_ != nullptr) {
    std::optional<VesselSample> v = stream_->At(t);
    if (v) {
      v->k = k;
      v->t_s = t;
    }
    return v;
  }
  const VesselSample truth = TrueOutput(k);
  return sensor_ ? Measured(truth) : truth;
}

VesselSample VesselMotionRole::TrueOutput(std::int64_t k) const {
  // Output(k) and Advance(k) both ask for it, with the model at step k: computed once.
  if (last_truth_.k == k) return last_truth_;
  const double t = StepTime(p_.sim, k);
  VesselSample& v = last_truth_;
  v = VesselSample{};
  v.k = k;
  v.t_s = t;
  v.state = plant_.state();
  v.kinematics = plant_.Kinematics();
  v.truth = plant_.DisturbanceAt(t);
  if (waves_) {
    // The waves move the deck in heave, roll and pitch (docs/modelling.md W3); the 4-DOF
    // model keeps surge, sway and yaw. The heave is known exactly: no heave disturbance term.
    const core::DeckMotion d = waves_->At(t);
    v.state.z2_m = p_.vessel_initial.z2_m + d.heave_m;
    v.state.w2_mps = d.heave_rate_mps;
    v.kinematics.z2_m = v.state.z2_m;
    v.kinematics.w2_mps = d.heave_rate_mps;
    v.kinematics.heave_acc_mps2 = d.heave_acc_mps2;
    v.deck = {d.roll_rad, d.pitch_rad, d.roll_rate_radps, d.pitch_rate_radps};
    v.truth.d_tf[2] = 0.0;
  }
  return v;
}

std::string Role::NoOutput(std::int64_t k) const {
  return "no output for step " + std::to_string(k);
}

std::string VesselMotionRole::NoOutput(std::int64_t k) const {
  return stream_ != nullptr ? stream_->Gap(StepTime(p_.sim, k)) : Role::NoOutput(k);
}

bool VesselMotionRole::Step(std::int64_t k, const StepSamples&, StepSamples& out) {
  if (k > 0) Advance(k - 1);
  last_k_ = k;
  out.vessel = Output(k);
  return out.vessel.has_value();
}

// Realtime: the vessel of step k published, then t_k -> t_k+1 (a stall's past steps advance
// without publishing: the deck has moved on).
bool VesselMotionRole::StepLive(const LiveSamples& in, LiveOut& out) {
  if (in.publish) {
    StepSamples s;
    s.vessel = Output(in.k);
    if (!s.vessel) return false;
    out.Publish(s);
  }
  if (in.k < ControlSteps(p_.sim)) Advance(in.k);
  return true;
}

bool VesselMotionRole::Paced() const {
  return stream_ == nullptr || stream_->paced();
}

std::string VesselMotionRole::Describe() const {
  return ", vessel from " + (stream_ != nullptr ? stream_->Describe() : std::string("the model"));
}

VesselSample VesselMotionRole::Measured(const VesselSample& truth) const {
  // The sensor's newest sample delivered at step k: taken at step m (before the run, step 0).
  const std::int64_t taken = std::max<std::int64_t>(truth.k - sensor_latency_, 0);
  const std::int64_t j = taken / sensor_period_, m = j * sensor_period_;
  const VesselSample* at = &truth;
  if (m != truth.k) {
    const VesselSample& h = history_[static_cast<std::size_t>(m) % history_.size()];
    if (h.k == m) at = &h;  // else (steps advanced without a sample kept): the truth of now
  }
  const core::DeckSensorError e = core::SampleError(p_.sensor.params, heave_noise_rms_m_, j);
  VesselSample v = truth;
  v.state.z2_m = at->state.z2_m + e.z2_m;
  v.state.w2_mps = at->state.w2_mps + e.w2_mps;
  v.kinematics.z2_m = v.state.z2_m;
  v.kinematics.w2_mps = v.state.w2_mps;
  v.kinematics.heave_acc_mps2 = at->kinematics.heave_acc_mps2 + e.heave_acc_mps2;
  v.deck.roll_rad = at->deck.roll_rad + e.roll_rad;
  v.deck.pitch_rad = at->deck.pitch_rad + e.pitch_rad;
  v.deck.roll_rate_radps = at->deck.roll_rate_radps + e.roll_rate_radps;
  v.deck.pitch_rate_radps = at->deck.pitch_rate_radps + e.pitch_rate_radps;
  v.sensor_error = DeckErrorOf(v, truth);  // at this step
  return v;
}

core::DeckSensorError DeckErrorOf(const VesselSample& measured, const VesselSample& truth) {
  const VesselSample& v = measured;
  return {v.state.z2_m - truth.state.z2_m,
          v.state.w2_mps - truth.state.w2_mps,
          v.kinematics.heave_acc_mps2 - truth.kinematics.heave_acc_mps2,
          v.deck.roll_rad - truth.deck.roll_rad,
          v.deck.pitch_rad - truth.deck.pitch_rad,
          v.deck.roll_rate_radps - truth.deck.roll_rate_radps,
          v.deck.pitch_rate_radps - truth.deck.pitch_rate_radps};
}

VesselSample TrueVessel(const VesselSample& measured) {
  const core::DeckSensorError& e = measured.sensor_error;
  VesselSample v = measured;
  v.state.z2_m -= e.z2_m;
  v.state.w2_mps -= e.w2_mps;
  v.kinematics.z2_m = v.state.z2_m;
  v.kinematics.w2_mps = v.state.w2_mps;
  v.kinematics.heave_acc_mps2 -= e.heave_acc_mps2;
  v.deck.roll_rad -= e.roll_rad;
  v.deck.pitch_rad -= e.pitch_rad;
  v.deck.roll_rate_radps -= e.roll_rate_radps;
  v.deck.pitch_rate_radps -= e.pitch_rate_radps;
  v.sensor_error = {};
  return v;
}

void VesselMotionRole::Advance(std::int64_t k) {
  last_k_ = std::max(last_k_, k + 1);
  if (stream_ != nullptr) return;
  if (sensor_) history_[static_cast<std::size_t>(k) % history_.size()] = TrueOutput(k);
  const int sub = PlantStepsPerControlStep(p_.sim);
  for (int j = 0; j < sub; ++j) plant_.Step(PlantTime(p_.sim, k, j), p_.sim.plant_dt_s);
}

}  // namespace shipland::sim
