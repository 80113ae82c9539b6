#include "shipland/sim/simulator.hpp"

#include <cmath>

namespace shipland::sim {

namespace {
std::int64_t Ratio(double a, double b) {
  return static_cast<std::int64_t>(std::llround(a / b));
}
}  // namespace

std::int64_t Scenario::ControlSteps() const {
  return Ratio(sim.horizon_s, sim.control_dt_s);
}
int Scenario::PlantStepsPerControlStep() const {
  return static_cast<int>(Ratio(sim.control_dt_s, sim.plant_dt_s));
}
int Scenario::PlantStepsPerNoiseDraw() const {
  return static_cast<int>(Ratio(sim.noise_dt_s, sim.plant_dt_s));
}

core::Vec4 TrueLumpedDisturbance(const Scenario& s, const core::QuadrotorPlant& quad,
                                 const core::VesselPlant& vessel, double t,
                                 const core::ControlOutput& control, core::Vec4* d_out) {
  const core::Vec4 d =
      core::ModelDisturbance(s.quadrotor, s.vessel, quad.state().eta_rad, quad.DisturbanceAt(t),
                             vessel.DisturbanceAt(t));  // (8)
  if (d_out != nullptr) *d_out = d;
  return control.U - control.U0 + d;  // (12)
}

Simulator::Simulator(const Scenario& scenario)
    : scenario_(scenario),
      steps_(scenario.ControlSteps()),
      substeps_(scenario.PlantStepsPerControlStep()),
      quad_(scenario.quadrotor, scenario.quadrotor_disturbance, scenario.PlantStepsPerNoiseDraw(),
            scenario.sim.seed),
      vessel_(scenario.vessel, scenario.vessel_disturbance),
      observer_(scenario.observer),
      controller_(scenario.controller) {
  Reset();
}

void Simulator::Reset() {
  quad_.Reset(scenario_.quadrotor_initial);
  vessel_.Reset(scenario_.vessel_initial);
  record_ = StepRecord{};
  Sense(0.0);
  observer_.Reset(record_.rel);
  Command(0.0);
}

void Simulator::Advance() {
  const std::int64_t k = record_.k;
  const double dt_plant = scenario_.sim.plant_dt_s;
  const std::int64_t i0 = k * substeps_;
  for (int j = 0; j < substeps_; ++j) {
    const double t = static_cast<double>(i0 + j) * dt_plant;
    vessel_.Step(t, dt_plant);
    quad_.Step(t, dt_plant, record_.input);
  }
  const core::Vec4 U0_prev = record_.control.U0;
  record_.k = k + 1;
  const double t = static_cast<double>(record_.k) * scenario_.sim.control_dt_s;
  Sense(t);
  observer_.Update(record_.rel, U0_prev, scenario_.sim.control_dt_s);
  Command(t);
}

void Simulator::Sense(double t) {
  record_.t_s = t;
  record_.quadrotor = quad_.state();
  record_.vessel = vessel_.state();
  record_.vessel_kinematics = vessel_.Kinematics();
  record_.rel =
      core::ComputeRelative(scenario_.quadrotor, quad_.state(), record_.vessel_kinematics);
}

void Simulator::Command(double t) {
  record_.Dhat = observer_.Dhat();
  record_.control = controller_.Compute(record_.rel, record_.Dhat, scenario_.reference);
  record_.input =
      core::ThrustTorqueFromInput(scenario_.quadrotor, quad_.state().eta_rad, record_.control.U);
  record_.D = TrueLumpedDisturbance(scenario_, quad_, vessel_, t, record_.control, &record_.d);
}

}  // namespace shipland::sim
