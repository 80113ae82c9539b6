// Figures for the core: one controller step, one observer step, one RK4 plant step, and the
// simulator on the paper's scenario as a multiple of real time (without file output).
#include <benchmark/benchmark.h>

#include "shipland/config/scenario_config.hpp"
#include "shipland/core/controller.hpp"
#include "shipland/core/observer.hpp"
#include "shipland/core/plant.hpp"
#include "shipland/sim/simulator.hpp"

using namespace shipland;

namespace {

sim::Scenario Paper() {
  return config::LoadScenarioFile(std::string(SHIPLAND_SOURCE_DIR) + "/configs/paper.yaml")
      .scenario;
}

// A relative state from the paper's initial conditions.
struct Fixture {
  sim::Scenario s = Paper();
  core::QuadrotorPlant quad{s.quadrotor, s.quadrotor_disturbance, 1, 1};
  core::VesselPlant vessel{s.vessel, s.vessel_disturbance};
  core::RelativeState rel;
  Fixture() {
    quad.Reset(s.quadrotor_initial);
    vessel.Reset(s.vessel_initial);
    rel = core::ComputeRelative(s.quadrotor, quad.state(), vessel.Kinematics());
  }
};

void BM_ControllerStep(benchmark::State& state) {
  Fixture f;
  core::BacksteppingController c(f.s.controller);
  core::Vec4 Dhat = core::Vec4::Constant(0.01);
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.rel);
    core::ControlOutput out = c.Compute(f.rel, Dhat, f.s.reference);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ControllerStep);

void BM_ObserverStep(benchmark::State& state) {
  Fixture f;
  core::DisturbanceObserver obs(f.s.observer);
  obs.Reset(f.rel);
  const core::Vec4 U0 = core::Vec4::Constant(1.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.rel);
    benchmark::DoNotOptimize(obs.Update(f.rel, U0, 1e-3));
  }
}
BENCHMARK(BM_ObserverStep);

// What the air side does per step: relative model (7)-(9), observer (13), controller (26).
void BM_RelativeObserverController(benchmark::State& state) {
  Fixture f;
  core::DisturbanceObserver obs(f.s.observer);
  core::BacksteppingController c(f.s.controller);
  obs.Reset(f.rel);
  core::ControlOutput out;
  const core::VesselKinematics vk = f.vessel.Kinematics();
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.quad);
    const core::RelativeState rel = core::ComputeRelative(f.s.quadrotor, f.quad.state(), vk);
    obs.Update(rel, out.U0, 1e-3);
    out = c.Compute(rel, obs.Dhat(), f.s.reference);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_RelativeObserverController);

void BM_QuadrotorRk4Step(benchmark::State& state) {
  Fixture f;
  core::QuadrotorInput in;
  in.F_total_N = 19.6;
  double t = 0;
  for (auto _ : state) {
    f.quad.Step(t, 1e-6, in);  // tiny step: the state stays near the initial one
    t += 1e-6;
    benchmark::DoNotOptimize(f.quad.state());
  }
}
BENCHMARK(BM_QuadrotorRk4Step);

void BM_VesselRk4Step(benchmark::State& state) {
  Fixture f;
  double t = 0;
  for (auto _ : state) {
    f.vessel.Step(t, 1e-6);
    t += 1e-6;
    benchmark::DoNotOptimize(f.vessel.state());
  }
}
BENCHMARK(BM_VesselRk4Step);

// The whole 60 s paper scenario; the counter real_time_x is simulated seconds per wall second.
void BM_SimulatorPaperScenario(benchmark::State& state) {
  const sim::Scenario s = Paper();
  sim::Simulator simulator(s);
  for (auto _ : state) {
    simulator.Reset();
    while (!simulator.Done()) simulator.Advance();
    benchmark::DoNotOptimize(simulator.record());
  }
  state.counters["real_time_x"] = benchmark::Counter(
      s.sim.horizon_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] = benchmark::Counter(
      static_cast<double>(simulator.control_steps()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatorPaperScenario)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
