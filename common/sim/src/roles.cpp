#include "shipland/sim/roles.hpp"

#include <cmath>

#include "shipland/core/checks.hpp"

namespace shipland::sim {

namespace {
// The step settings every role derives its times from (the core checks its own parameters).
const Scenario& Checked(const Scenario& s) {
  core::RequirePositive("sim.horizon_s", s.sim.horizon_s);
  core::RequirePositive("sim.plant_dt_s", s.sim.plant_dt_s);
  core::RequirePositive("sim.control_dt_s", s.sim.control_dt_s);
  core::RequirePositive("sim.noise_dt_s", s.sim.noise_dt_s);
  if (s.PlantStepsPerControlStep() < 1 || s.PlantStepsPerNoiseDraw() < 1 || s.ControlSteps() < 1) {
    throw core::ParameterError(
        "sim: control_dt_s and noise_dt_s must be whole multiples of plant_dt_s, and horizon_s "
        "at least one control step");
  }
  return s;
}
}  // namespace

core::Vec4 HoverU(const Scenario& s) {
  return core::Vec4(s.quadrotor.gravity_mps2, 0.0, 0.0, 0.0);
}

double StepTime(const Scenario& s, std::int64_t k) {
  return static_cast<double>(k) * s.sim.control_dt_s;
}

double PlantTime(const Scenario& s, std::int64_t k, int j) {
  return static_cast<double>(k * s.PlantStepsPerControlStep() + j) * s.sim.plant_dt_s;
}

// --- vessel_motion ---------------------------------------------------------------------------

VesselMotionRole::VesselMotionRole(const Scenario& s, const VesselStream* stream)
    : s_(Checked(s)), stream_(stream), plant_(s.vessel, s.vessel_disturbance) {
  Reset();
}

void VesselMotionRole::Reset() {
  plant_.Reset(s_.vessel_initial);
}

std::optional<VesselSample> VesselMotionRole::Output(std::int64_t k) const {
  const double t = StepTime(s_, k);
  if (stream_ != nullptr) {
    std::optional<VesselSample> v = stream_->At(t);
    if (v) {
      v->k = k;
      v->t_s = t;
    }
    return v;
  }
  VesselSample v;
  v.k = k;
  v.t_s = t;
  v.state = plant_.state();
  v.kinematics = plant_.Kinematics();
  v.truth = plant_.DisturbanceAt(t);
  return v;
}

void VesselMotionRole::Advance(std::int64_t k) {
  if (stream_ != nullptr) return;
  const int sub = s_.PlantStepsPerControlStep();
  for (int j = 0; j < sub; ++j) plant_.Step(PlantTime(s_, k, j), s_.sim.plant_dt_s);
}

// --- quadrotor_plant -------------------------------------------------------------------------

QuadrotorPlantRole::QuadrotorPlantRole(const Scenario& s)
    : s_(Checked(s)),
      plant_(s.quadrotor, s.quadrotor_disturbance, s.PlantStepsPerNoiseDraw(), s.sim.seed) {
  Reset();
}

void QuadrotorPlantRole::Reset() {
  plant_.Reset(s_.quadrotor_initial);
  command_k_ = kNoCommand;
}

QuadrotorSample QuadrotorPlantRole::Output(std::int64_t k) const {
  QuadrotorSample q;
  q.k = k;
  q.t_s = StepTime(s_, k);
  q.state = plant_.state();
  q.truth = plant_.DisturbanceAt(q.t_s);
  q.command_k = command_k_;
  return q;
}

void QuadrotorPlantRole::Advance(std::int64_t k, const core::QuadrotorInput& input,
                                 std::int64_t command_k) {
  const int sub = s_.PlantStepsPerControlStep();
  for (int j = 0; j < sub; ++j) plant_.Step(PlantTime(s_, k, j), s_.sim.plant_dt_s, input);
  command_k_ = command_k;
}

core::QuadrotorInput QuadrotorPlantRole::HoverInput() const {
  return core::ThrustTorqueFromInput(s_.quadrotor, s_.quadrotor_initial.eta_rad, HoverU(s_));
}

// --- disturbance_observer --------------------------------------------------------------------

ObserverRole::ObserverRole(const Scenario& s) : s_(Checked(s)), observer_(s.observer) {}

EstimateSample ObserverRole::Step(std::int64_t k, const core::RelativeState& rel,
                                  const core::Vec4& U0_prev, double dt_s) {
  if (!started_) {
    observer_.Reset(rel);
    started_ = true;
  } else {
    observer_.Update(rel, U0_prev, dt_s);  // (13)
  }
  EstimateSample e;
  e.k = k;
  e.t_s = StepTime(s_, k);
  e.Dhat = observer_.Dhat();
  e.z = observer_.z();
  return e;
}

EstimateSample ObserverRole::Step(const QuadrotorSample& q, const core::VesselKinematics& v,
                                  const core::Vec4& U0_prev, double dt_s) {
  return Step(q.k, core::ComputeRelative(s_.quadrotor, q.state, v), U0_prev, dt_s);
}

// --- landing_controller ----------------------------------------------------------------------

ControllerRole::ControllerRole(const Scenario& s) : s_(Checked(s)), controller_(s.controller) {}

CommandSample ControllerRole::Step(std::int64_t k, const core::RelativeState& rel,
                                   const core::QuadrotorState& x1, const core::Vec4& Dhat) const {
  CommandSample c;
  c.k = k;
  c.t_s = StepTime(s_, k);
  c.control = controller_.Compute(rel, Dhat, s_.reference);  // (16)-(27), (10)
  c.input = core::ThrustTorqueFromInput(s_.quadrotor, x1.eta_rad, c.control.U);
  c.e1 = rel.e1;
  c.e2 = rel.e2;
  c.within_touchdown_band = std::abs(rel.e1[0]) < kTouchdownBand_m;
  return c;
}

CommandSample ControllerRole::Step(const QuadrotorSample& q, const core::VesselKinematics& v,
                                   const core::Vec4& Dhat) const {
  return Step(q.k, core::ComputeRelative(s_.quadrotor, q.state, v), q.state, Dhat);
}

core::Vec4 TrueLumpedDisturbance(const Scenario& s, const core::Vec3& eta1_rad,
                                 const core::QuadrotorDisturbanceTerms& quad_truth,
                                 const core::VesselDisturbanceTerms& vessel_truth,
                                 const core::ControlOutput& control, core::Vec4* d_out) {
  const core::Vec4 d =
      core::ModelDisturbance(s.quadrotor, s.vessel, eta1_rad, quad_truth, vessel_truth);  // (8)
  if (d_out != nullptr) *d_out = d;
  return control.U - control.U0 + d;  // (12)
}

}  // namespace shipland::sim
