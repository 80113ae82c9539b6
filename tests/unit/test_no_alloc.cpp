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

// The four roles as a component process runs them, one step each, from their samples.
TEST(NoAlloc, RoleStepsAllocateNothing) {
  sim::Scenario s;  // the paper's numbers are the structs' defaults
  s.quadrotor_initial.eta_rad = core::Vec3(-0.17, 0.17, 0.0);
  sim::VesselMotionRole vessel(s);
  sim::QuadrotorPlantRole plant(s);
  sim::ObserverRole observer(s);
  const sim::ControllerRole controller(s);
  sim::CommandSample command;
  sim::EstimateSample e;
  command.input = plant.HoverInput();
  const long n = AllocationsIn([&] {
    for (std::int64_t k = 0; k < 100; ++k) {
      const sim::VesselSample v = *vessel.Output(k);
      const sim::QuadrotorSample q = plant.Output(k);
      const core::Vec4 Dhat = controller.EstimateFor(q, v.kinematics, k > 0 ? &e : nullptr);
      const core::Vec4 U0_prev = command.control.U0;
      command = controller.Step(q, v.kinematics, Dhat);
      e = observer.Step(q, v.kinematics, U0_prev, s.sim.control_dt_s, command.control.U0, k);
      plant.Advance(k, command.input, k);
      vessel.Advance(k);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(command.control.U.allFinite());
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
