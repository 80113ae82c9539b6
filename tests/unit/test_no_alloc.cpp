// A control step allocates nothing. Two guards watch it: Eigen's own (this target compiles the
// core with EIGEN_RUNTIME_NO_MALLOC), and a count of every global operator new in the process.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "shipland/core/controller.hpp"
#include "shipland/core/observer.hpp"
#include "shipland/core/plant.hpp"
#include "shipland/sim/simulator.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

using namespace shipland;

namespace {
// Runs fn with both guards armed and returns how many allocations it made.
template <typename Fn>
long AllocationsIn(Fn&& fn) {
  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  fn();
  Eigen::internal::set_is_malloc_allowed(true);
  return g_allocations.load() - before;
}
}  // namespace

TEST(NoAlloc, GuardsCatchAnAllocation) {
  // The counter sees a heap allocation (so a zero below means something) ...
  EXPECT_GT(AllocationsIn([] {
              std::vector<int> v(100);
              EXPECT_EQ(v.size(), 100u);
            }),
            0);
  // ... and Eigen's guard aborts on a dynamic-size Eigen allocation.
  EXPECT_DEATH(AllocationsIn([] {
                 Eigen::VectorXd v(50);
                 v.setZero();
               }),
               "");
}

TEST(NoAlloc, ObserverControllerAndPlantStepsAllocateNothing) {
  sim::Scenario s;  // the paper's numbers are the structs' defaults
  core::QuadrotorPlant quad(s.quadrotor, s.quadrotor_disturbance, 1, 1);
  core::VesselPlant vessel(s.vessel, s.vessel_disturbance);
  core::QuadrotorState x0;
  x0.eta_rad = core::Vec3(-0.17, 0.17, 0.0);
  quad.Reset(x0);
  vessel.Reset(core::VesselState{});
  core::DisturbanceObserver obs(s.observer);
  core::BacksteppingController ctrl(s.controller);
  obs.Reset(core::ComputeRelative(s.quadrotor, quad.state(), vessel.Kinematics()));
  core::ControlOutput out;
  const long n = AllocationsIn([&] {
    for (int k = 0; k < 100; ++k) {
      const core::QuadrotorInput in =
          core::ThrustTorqueFromInput(s.quadrotor, quad.state().eta_rad, out.U);
      vessel.Step(k * 1e-3, 1e-3);
      quad.Step(k * 1e-3, 1e-3, in);
      const core::RelativeState rel =
          core::ComputeRelative(s.quadrotor, quad.state(), vessel.Kinematics());
      const core::Vec4 U0_prev = out.U0;
      obs.Update(rel, U0_prev, 1e-3);
      out = ctrl.Compute(rel, obs.Dhat(), s.reference);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(out.U.allFinite());
}

TEST(NoAlloc, SimulatorAdvanceAllocatesNothing) {
  sim::Scenario s;
  s.quadrotor_initial.eta_rad = core::Vec3(-0.17, 0.17, 0.0);
  s.sim.horizon_s = 1.0;
  sim::Simulator simulator(s);
  const long n = AllocationsIn([&] {
    while (!simulator.Done()) simulator.Advance();
  });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(simulator.record().k, 1000);
}
