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

Simulator::Simulator(const Scenario& scenario)
    : scenario_(scenario),
      steps_(scenario_.ControlSteps()),
      vessel_(scenario_),
      plant_(scenario_),
      observer_(scenario_),
      controller_(scenario_) {
  Reset();
}

void Simulator::Reset() {
  vessel_.Reset();
  plant_.Reset();
  observer_.Reset();
  controller_.Reset();
  record_ = StepRecord{};
  Close(0, core::Vec4::Zero());
}

void Simulator::Advance() {
  const std::int64_t k = record_.k;
  plant_.Advance(k, record_.input, k);
  vessel_.Advance(k);
  Close(k + 1, record_.control.U0);
}

void Simulator::Close(std::int64_t k, const core::Vec4& U0_prev) {
  // The model always has a sample (no stream is bound here).
  const VesselSample v = *vessel_.Output(k);
  const QuadrotorSample q = plant_.Output(k);
  record_.k = k;
  record_.t_s = q.t_s;
  record_.quadrotor = q.state;
  record_.vessel = v.state;
  record_.vessel_kinematics = v.kinematics;
  // One relative model for both air-side roles (each computes the same from its inputs).
  record_.rel = core::ComputeRelative(scenario_.quadrotor, q.state, v.kinematics);
  record_.Dhat = observer_.Step(k, record_.rel, U0_prev, scenario_.sim.control_dt_s).Dhat;
  // Nothing is ever stale in one process: the ladder stays at TRACKING unless the loop leaves
  // the relative envelope.
  ControllerRole::Inputs in;
  in.now_s = q.t_s;
  in.views = ControllerRole::FreshViews(k);
  in.q = &q;
  in.vessel = &v.kinematics;
  in.vessel_new = true;
  in.Dhat = &record_.Dhat;
  const CommandSample c = controller_.Step(in, nullptr);
  record_.control = c.control;
  record_.input = c.input;
  record_.D =
      TrueLumpedDisturbance(scenario_, q.state.eta_rad, q.truth, v.truth, c.control, &record_.d);
}

}  // namespace shipland::sim
