// A control step allocates nothing: the roles as shipland's libraries build them (the ones every
// process and `shipland sim` link), stepped as the lockstep processes and the simulator step them
// (Role::Step) and through the realtime face the processes run (Role::StepLive), over the paper and
// over configs/sea_state_4.yaml (the deck window and its predictors' refits, the gear, the loop
// over the deck, the sensor, the landing's phase changes, a touchdown). This program replaces the C
// library's malloc family, so that every heap allocation is counted: operator new's and Eigen's
// (which calls malloc) alike.
#include <execinfo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "shipland/config/scenario_config.hpp"
#include "shipland/core/deck_predictor.hpp"
#include "shipland/sim/roles.hpp"
#include "shipland/sim/simulator.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SHIPLAND_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SHIPLAND_SANITIZED 1
#endif
#endif

namespace {
// Allocations made by a thread while it counts (a sanitizer's runtime owns malloc: there the
// counter is not installed and the tests say so).
thread_local bool t_counting = false;
thread_local long t_allocations = 0;
// SHIPLAND_NO_ALLOC_TRACE=1: the call stack of each allocation counted, on stderr (for finding
// what allocates; `c++filt` reads the names).
const bool g_trace = std::getenv("SHIPLAND_NO_ALLOC_TRACE") != nullptr;
void Count() {
  if (!t_counting) return;
  ++t_allocations;
  if (g_trace) {
    t_counting = false;  // backtrace itself may allocate once
    void* frames[24];
    const int n = backtrace(frames, 24);
    (void)!write(2, "allocation:\n", 12);
    backtrace_symbols_fd(frames, n, 2);
    t_counting = true;
  }
}
}  // namespace

#ifndef SHIPLAND_SANITIZED
extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t n);
void* __libc_memalign(std::size_t alignment, std::size_t n);
void __libc_free(void* p);

void* malloc(std::size_t n) {
  Count();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  Count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  Count();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  Count();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  Count();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  Count();
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) {
  __libc_free(p);
}
}
#endif

using namespace shipland;

namespace {

#ifdef SHIPLAND_SANITIZED
#define SKIP_WHERE_SANITIZED() \
  GTEST_SKIP() << "a sanitizer's runtime owns malloc here: allocations cannot be counted"
#else
#define SKIP_WHERE_SANITIZED() (void)0
#endif

// Runs fn while counting and returns how many allocations it made.
template <typename Fn>
long AllocationsIn(Fn&& fn) {
  t_allocations = 0;
  t_counting = true;
  fn();
  t_counting = false;
  return t_allocations;
}

sim::Scenario Shipped(const std::string& name) {
  return config::LoadScenarioFile(std::string(SHIPLAND_SOURCE_DIR) + "/configs/" + name).scenario;
}

}  // namespace

TEST(NoAlloc, TheCounterSeesOperatorNewAndEigen) {
  SKIP_WHERE_SANITIZED();
  EXPECT_GT(AllocationsIn([] {
              std::vector<int> v(100);
              EXPECT_EQ(v.size(), 100u);
            }),
            0);
  EXPECT_GT(AllocationsIn([] {
              Eigen::VectorXd v(50);
              v.setZero();
              EXPECT_EQ(v.sum(), 0.0);
            }),
            0);
  EXPECT_EQ(AllocationsIn([] {
              Eigen::Matrix<double, 4, 4> m = Eigen::Matrix<double, 4, 4>::Identity();
              EXPECT_EQ(m.trace(), 4.0);
            }),
            0);
}

// The deck predictor's samples, refits and forecasts, once it is constructed and reserved.
TEST(NoAlloc, DeckPredictorRefitsAndForecastsAllocateNothing) {
  SKIP_WHERE_SANITIZED();
  core::DeckPredictorParams p;
  p.window_s = 30.0;
  p.first_fit_s = 12.0;  // refits while the history still grows, then over a full window
  core::DeckPredictor predictor(p);
  predictor.Reserve(60);
  std::vector<double> path, error;
  path.reserve(61);
  error.reserve(61);
  std::int64_t fits = 0;
  const long n = AllocationsIn([&] {
    double last_mean_forecast = 0.0;
    for (int i = 0; i < 60000; ++i) {  // 60 s at 1 kHz
      const double t = i * 1e-3;
      predictor.Add(t, std::sin(0.7 * t) + 0.3 * std::sin(1.9 * t + 0.4));
      if (predictor.ready() && i % 200 == 0) {
        predictor.Path(60, path);
        predictor.PathError(60, error);
        last_mean_forecast += path.back();
        ++fits;
      }
    }
    EXPECT_TRUE(std::isfinite(last_mean_forecast));
  });
  EXPECT_EQ(n, 0);
  EXPECT_GT(fits, 200);
  ASSERT_EQ(path.size(), 61u);
  EXPECT_EQ(error.size(), 61u);
}

// The four roles' Role::Step, as `shipland sim` and the lockstep processes step them.
TEST(NoAlloc, ThePapersStepsAllocateNothing) {
  SKIP_WHERE_SANITIZED();
  sim::Scenario s = Shipped("paper.yaml");
  s.sim.horizon_s = 5.0;
  sim::Simulator simulator(s);
  const long n = AllocationsIn([&] {
    while (!simulator.Done()) simulator.Advance();
  });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(simulator.record().k, 5000);
}

// Sea state 4 over its whole horizon: from step 1 on (step 0 sizes what it keeps), no step of
// any role allocates, through the deck window's first fit and refits, the final descent, the
// touchdown and the rest on the deck.
TEST(NoAlloc, SeaState4StepsAllocateNothingFromStepOne) {
  SKIP_WHERE_SANITIZED();
  const sim::Scenario s = Shipped("sea_state_4.yaml");
  ASSERT_TRUE(s.landing.window.on);
  sim::Simulator simulator(s);
  simulator.Advance();  // step 1
  long allocations = 0;
  std::int64_t first_allocating_step = -1;
  bool final_phase = false, forecast = false;
  while (!simulator.Done()) {
    const long n = AllocationsIn([&] { simulator.Advance(); });
    if (n > 0 && first_allocating_step < 0) first_allocating_step = simulator.record().k;
    allocations += n;
    final_phase = final_phase || simulator.record().phase == sim::LandingPhase::kFinal;
    forecast = forecast || simulator.record().forecast.valid;
  }
  EXPECT_EQ(allocations, 0) << "first at step " << first_allocating_step;
  // What the run went through: a forecast (the predictors fitted), the final descent, a
  // touchdown within the limits and the rest of the run on the deck.
  EXPECT_TRUE(forecast);
  EXPECT_TRUE(final_phase);
  ASSERT_TRUE(simulator.touchdown().has_value());
  EXPECT_TRUE(simulator.touchdown()->within_limits());
  EXPECT_TRUE(simulator.record().on_deck);
}

// The realtime face (Role::StepLive) as the runtime drives it, with its inputs' samples and
// views as the runtime gives them: what a live step publishes is kept in storage sized before
// the run, the observer's command history is a ring, the reports go to a sink that keeps
// nothing. Nothing here allocates unless a role does.
class LiveBench final : public sim::LiveHistory, public sim::LiveOut, public sim::RoleReport {
 public:
  LiveBench() : commands_(4096) {}
  bool At(sim::StepSlot slot, std::int64_t k, sim::StepSamples& into) const override {
    if (slot != sim::StepSlot::kCommand || k < 0) return false;
    const auto& c = commands_[static_cast<std::size_t>(k) % commands_.size()];
    if (!c || c->k != k) return false;
    into.command = c;
    return true;
  }
  void Publish(const sim::StepSamples& out) override {
    if (out.vessel) last.vessel = out.vessel;
    if (out.quadrotor) last.quadrotor = out.quadrotor;
    if (out.estimate) last.estimate = out.estimate;
    if (out.command) {
      last.command = out.command;
      commands_[static_cast<std::size_t>(out.command->k) % commands_.size()] = out.command;
      statuses += out.status_due;
    }
  }
  void Used(sim::StepSlot) override { ++used; }
  void Note(sim::NoteLevel, const char*) override { ++notes; }
  void Figure(const char*, double) override { ++figures; }
  double loop_s() const override { return 0.0; }

  // A step's inputs: each given sample fresh, new, of step newest_seq.
  sim::LiveSamples Live(std::int64_t k, double now_s, const sim::StepSamples& in) const {
    sim::LiveSamples l;
    l.k = k;
    l.now_s = now_s;
    l.in = &in;
    l.history = this;
    for (auto& input : l.inputs) {
      input.view.heard = true;
      input.view.newest_seq = k;
      input.is_new = true;
      input.received_s = now_s;
    }
    return l;
  }

  sim::StepSamples last;
  long statuses = 0, used = 0, notes = 0, figures = 0;

 private:
  std::vector<std::optional<sim::CommandSample>> commands_;
};

// The four roles' realtime face over sea state 4 as the processes step it on a quiet loop:
// the vessel and the plant paced at each step, the controller on each state (with the vessel
// state of its step and the estimate of the step before), the observer on each command (with
// the state it answers and the command history); each role's Report after its step. From step
// 1 (step 0 sizes what the roles keep) nothing allocates, through the window's refits, the
// final descent, the touchdown and the status rate.
TEST(NoAlloc, SeaState4LiveStepsAllocateNothingFromStepOne) {
  SKIP_WHERE_SANITIZED();
  const sim::Scenario s = Shipped("sea_state_4.yaml");
  sim::VesselMotionRole vessel(s);
  sim::QuadrotorPlantRole plant(s);
  sim::ObserverRole observer(s);
  sim::ControllerRole controller(s);
  LiveBench bench;
  const double dt = s.sim.control_dt_s;
  sim::StepSamples paced, for_plant, for_controller, for_observer;
  std::int64_t first_allocating_step = -1;
  long allocations = 0;
  bool touchdown = false, final_phase = false;
  const std::int64_t steps = s.ControlSteps();
  for (std::int64_t k = 0; k <= steps; ++k) {
    const long n = AllocationsIn([&] {
      const double now_s = static_cast<double>(k) * dt;
      ASSERT_TRUE(vessel.StepLive(bench.Live(k, now_s, paced), bench));
      vessel.Report(bench);
      // The plant flies the newest command (of the step before) and meets the newest deck.
      for_plant.vessel = bench.last.vessel;
      for_plant.command = bench.last.command;
      ASSERT_TRUE(plant.StepLive(bench.Live(k, now_s, for_plant), bench));
      plant.Report(bench);
      touchdown = touchdown || bench.last.quadrotor->touchdown.has_value();
      for_controller.quadrotor = bench.last.quadrotor;
      for_controller.vessel = bench.last.vessel;
      for_controller.estimate = bench.last.estimate;
      ASSERT_TRUE(controller.StepLive(bench.Live(k, now_s, for_controller), bench));
      controller.Report(bench);
      final_phase = final_phase || bench.last.command->phase == sim::LandingPhase::kFinal;
      for_observer.quadrotor = bench.last.quadrotor;
      for_observer.vessel = bench.last.vessel;
      for_observer.command = bench.last.command;
      ASSERT_TRUE(observer.StepLive(bench.Live(k, now_s, for_observer), bench));
      observer.Report(bench);
      ASSERT_TRUE(plant.Fault().empty());
    });
    if (k == 0) continue;  // step 0 sizes what the roles keep
    if (n > 0 && first_allocating_step < 0) first_allocating_step = k;
    allocations += n;
  }
  EXPECT_EQ(allocations, 0) << "first at step " << first_allocating_step;
  EXPECT_TRUE(final_phase);
  EXPECT_TRUE(touchdown);
  EXPECT_EQ(bench.last.estimate->k, steps) << "every command was answered with an estimate";
  EXPECT_GT(bench.statuses, 0);
  EXPECT_GT(bench.notes, 0) << "the landing's phase changes and the touchdown are reported";
  EXPECT_EQ(controller.mode(), sim::FlightMode::kTracking);
}
