#include "shipland/sim/simulator.hpp"

#include <cmath>
#include <stdexcept>

#include "shipland/sim/topology.hpp"

namespace shipland::sim {

Simulator::Simulator(const Scenario& scenario, const VesselStream* stream)
    : scenario_(scenario),
      steps_(scenario_.ControlSteps()),
      vessel_(scenario_, stream),
      plant_(scenario_),
      observer_(scenario_),
      controller_(scenario_) {
  // The diagram: each role of the topology, in the order its step needs (the writers of its
  // inputs of the same step first), with the inputs the topology declares for it in lockstep.
  for (const std::string& name : topology::StepOrder()) {
    const Which role = name == topology::kVesselMotion          ? Which::kVessel
                       : name == topology::kQuadrotorPlant      ? Which::kPlant
                       : name == topology::kDisturbanceObserver ? Which::kObserver
                                                                : Which::kController;
    Block b{role, {}};
    for (const auto& spec : topology::InputsOf(name, topology::Mode::kLockstep, &scenario_)) {
      if (spec.lag > 1) continue;  // a clock only (the vessel's lead): not read
      b.inputs.emplace_back(SlotOf(spec.topic), spec.lag == 0);
    }
    blocks_.push_back(std::move(b));
  }
  Reset();
}

Role& Simulator::RoleOf(Which w) {
  switch (w) {
    case Which::kVessel:
      return vessel_;
    case Which::kPlant:
      return plant_;
    case Which::kObserver:
      return observer_;
    case Which::kController:
      break;
  }
  return controller_;
}

void Simulator::Reset() {
  for (Block& b : blocks_) RoleOf(b.role).Reset();
  record_ = StepRecord{};
  now_ = StepSamples{};
  Close(0);
}

void Simulator::Advance() {
  Close(record_.k + 1);
}

void Simulator::Close(std::int64_t k) {
  prev_ = now_;
  for (Block& b : blocks_) {
    StepSamples in;
    for (const auto& [slot, this_step] : b.inputs) CopySlot(slot, this_step ? now_ : prev_, in);
    // Only a stream can have no sample (a model always has one).
    Role& role = RoleOf(b.role);
    if (!role.Step(k, in, now_)) throw std::runtime_error(role.NoOutput(k));
  }
  const VesselSample v = TrueVessel(*now_.vessel);
  const QuadrotorSample& q = *now_.quadrotor;
  const CommandSample& c = *now_.command;
  record_.k = k;
  record_.t_s = q.t_s;
  record_.quadrotor = q.state;
  record_.vessel = v.state;
  record_.vessel_kinematics = v.kinematics;
  record_.deck = v.deck;
  record_.sensor_error = now_.vessel->sensor_error;
  record_.rel = core::ComputeRelative(scenario_.quadrotor, q.state, v.kinematics);
  record_.Dhat = now_.estimate->Dhat;
  record_.control = c.control;
  record_.input = c.input;
  record_.phase = c.phase;
  record_.forecast = c.forecast;
  record_.deck_estimate = c.deck_estimate;
  record_.on_deck = q.on_deck;
  record_.landing_point_E = LandingPointOf(scenario_, v.state, v.deck);
  record_.D =
      TrueLumpedDisturbance(scenario_, q.state.eta_rad, q.truth, v.truth, c.control, &record_.d);
  record_.horizontal_D = TrueHorizontalDisturbance(scenario_, q.state.eta_rad, q.truth);
  record_.horizontal_Dhat = c.horizontal_dhat;
}

}  // namespace shipland::sim
