// The realtime rules of the controller and plant bindings, run exactly: each binding in a
// thread of this test over the loopback bus, on a manual steady clock (dds/manual_clock.hpp)
// that the test moves, with the test writing the binding's inputs and reading its outputs.
#include <gtest/gtest.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <thread>

#include "ShiplandTypes.h"
#include "shipland/components/bindings.hpp"
#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/loopback.hpp"
#include "shipland/dds/manual_clock.hpp"
#include "shipland/sim/roles.hpp"
#include "shipland/sim/topology.hpp"
#include "text_fixture.hpp"

namespace components = shipland::components;
namespace config = shipland::config;
namespace core = shipland::core;
namespace sdds = shipland::dds;
namespace msg = shipland::msg;
namespace sim = shipland::sim;
namespace topo = shipland::sim::topology;

namespace {

constexpr std::int64_t kT0 = 10'000'000'000;  // the manual clock's start: 10 s
constexpr std::int64_t kMs = 1'000'000;

// configs/paper.yaml in realtime with a 0.3 s horizon (300 steps of 1 ms).
std::string ShortRealtimeScenario(const std::string& name) {
  return shipland::testing::PaperWithHorizon("0.3", name, "realtime");
}

// The log lines of the bindings, to wait for what a user reads.
class LogLines final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  bool Has(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& l : lines_) {
      if (l.find(text) != std::string::npos) return true;
    }
    return false;
  }

 protected:
  void sink_it_(const spdlog::details::log_msg& m) override {
    lines_.emplace_back(m.payload.data(), m.payload.size());
  }
  void flush_() override {}

 private:
  std::vector<std::string> lines_;
};

// Waits (real time, up to 20 s) until ready() holds.
bool Eventually(const std::function<bool()>& ready) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < until) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return ready();
}

// Samples of one topic by seq, as the test's reader received them.
template <typename Sample>
struct Collected {
  std::mutex m;
  std::map<std::uint64_t, Sample> by_seq;
  std::size_t received = 0;  // every sample, also one of a seq already held
  bool Has(std::uint64_t seq) {
    std::lock_guard<std::mutex> lock(m);
    return by_seq.count(seq) > 0;
  }
  Sample At(std::uint64_t seq) {
    std::lock_guard<std::mutex> lock(m);
    return by_seq.at(seq);
  }
  std::size_t Size() {
    std::lock_guard<std::mutex> lock(m);
    return by_seq.size();
  }
  std::size_t Received() {
    std::lock_guard<std::mutex> lock(m);
    return received;
  }
};

// The test's end of the bus: the manual clock, the log, and as many readers of each output
// of `role` as the topology counts (the binding waits for them), collecting them all.
struct Bench {
  sdds::LoopbackBus bus;
  sdds::ManualClock clock{kT0};
  std::shared_ptr<LogLines> log = std::make_shared<LogLines>();
  std::vector<std::shared_ptr<void>> readers;
  Collected<msg::QuadrotorState> states;
  Collected<msg::LandingStatus> statuses;
  Collected<msg::ControlCommand> commands;
  std::vector<msg::ComponentStatus> component_status;
  std::mutex status_mutex;

  Bench() {
    sdds::SetSteadyClock(&clock);
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("realtime_bindings", log));
    readers.push_back(bus.MakeReader<msg::ComponentStatus>(
        topo::kComponentStatus,
        [this](const auto& r) {
          std::lock_guard<std::mutex> lock(status_mutex);
          component_status.push_back(r.sample);
        },
        nullptr));
  }
  ~Bench() { sdds::SetSteadyClock(nullptr); }

  template <typename Sample>
  void Collect(const char* topic, Collected<Sample>* into) {
    const int n = std::max(1, topo::ReaderCount(topic, topo::Mode::kRealtime, nullptr));
    for (int i = 0; i < n; ++i) {
      readers.push_back(bus.MakeReader<Sample>(
          topic,
          [into, i](const sdds::Received<Sample>& r) {
            if (into == nullptr || i > 0) return;
            std::lock_guard<std::mutex> lock(into->m);
            into->by_seq[r.sample.stamp().seq()] = r.sample;
            ++into->received;
          },
          nullptr));
    }
  }
  void Set(std::int64_t ns) { clock.Set(kT0 + ns); }
  // The figures of the binding's final (STOPPED) ComponentStatus.
  std::map<std::string, double> FinalFigures() {
    std::lock_guard<std::mutex> lock(status_mutex);
    std::map<std::string, double> out;
    for (const auto& s : component_status) {
      if (s.state() != msg::STOPPED) continue;
      for (const auto& f : s.figures()) out[f.name().to_string()] = f.value();
    }
    return out;
  }
};

// A binding's thread, ended and joined however the test leaves (an ASSERT returns early): end()
// makes the binding reach its last step.
struct Running {
  std::thread thread;
  std::function<void()> end;
  ~Running() {
    if (thread.joinable()) {
      end();
      thread.join();
    }
  }
};

// A vessel and a quadrotor that the test publishes from (the roles' own outputs, not moving).
struct Vehicles {
  explicit Vehicles(const sim::Scenario& s) : vessel(s), plant(s) {}
  sim::VesselMotionRole vessel;
  sim::QuadrotorPlantRole plant;
};

}  // namespace

// The plant's own failsafe: commands answer each state until step 20; the newest, received at
// 20.5 ms, is flown while it is at most failsafe.plant_command_timeout_s (0.1 s) old, so over
// step 120 (99.5 ms) and not over step 121 (100.5 ms), where the autopilot holds until
// commands return at step 200; the hold is released on the next step.
TEST(RealtimeBindings, ThePlantHoldsWhenItsNewestCommandIsOlderThanTheTimeoutAndNotBefore) {
  Bench b;
  components::Options o;
  o.config = ShortRealtimeScenario("shipland_rt_plant.yaml");
  components::Component plant(topo::kQuadrotorPlant, o, &b.bus);
  const sim::Scenario& s = plant.scenario();
  ASSERT_DOUBLE_EQ(s.failsafe.plant_command_timeout_s, 0.1);
  b.Collect<msg::QuadrotorState>(topo::kQuadrotorState, &b.states);
  auto command_out = b.bus.MakeWriter<msg::ControlCommand>(topo::kControlCommand);
  sim::ControllerRole controller(s);
  Vehicles vehicles(s);
  int rc = -1;
  // Ends by the clock: past the horizon, the plant skips to its last step.
  Running t{std::thread([&] { rc = components::BindQuadrotorPlant(plant); }),
            [&] { b.Set(1000 * 1000 * kMs); }};

  const std::int64_t steps = s.ControlSteps();
  for (std::int64_t n = 0; n <= steps; ++n) {
    ASSERT_TRUE(Eventually([&] { return b.states.Has(n); })) << "no QuadrotorState " << n;
    if (n == steps) break;
    // Step n -> n+1 is integrated: the plant sleeps until step n+1 is due.
    ASSERT_TRUE(b.clock.WaitForSleeper(kT0 + (n + 1) * kMs, std::chrono::seconds(20)));
    if (n <= 20 || n >= 200) {
      b.Set(n * kMs + kMs / 2);
      const auto q = sdds::QuadrotorSampleFromMsg(b.states.At(n));
      msg::ControlCommand m = sdds::CommandMsgOf(
          controller.Step(q, vehicles.vessel.Output(n)->kinematics, core::Vec4::Zero()));
      command_out->Publish(m);
    }
    b.Set((n + 1) * kMs);
  }
  t.thread.join();
  EXPECT_EQ(rc, 0);
  // State k + 1 says whether the hold flew over step k.
  auto held_over = [&](std::int64_t k) { return b.states.At(k + 1).autopilot_hold(); };
  EXPECT_TRUE(held_over(0)) << "before the first command the plant hovers under its hold";
  for (std::int64_t k = 1; k <= 120; ++k) EXPECT_FALSE(held_over(k)) << "step " << k;
  for (std::int64_t k = 121; k <= 200; ++k) EXPECT_TRUE(held_over(k)) << "step " << k;
  for (std::int64_t k = 201; k < steps; ++k) EXPECT_FALSE(held_over(k)) << "step " << k;
  EXPECT_EQ(b.states.At(121).command_seq(), 20u);
  EXPECT_TRUE(b.log->Has("(failsafe.plant_command_timeout_s) at step 121: the autopilot holds"));
  EXPECT_TRUE(b.log->Has("commands are back at step 201: following ControlCommand 200"));
  // The hold keeps the altitude where it engaged.
  const double engaged_at = b.states.At(121).p_E_m()[2];
  for (std::int64_t k = 122; k <= 201; ++k) {
    EXPECT_NEAR(b.states.At(k).p_E_m()[2], engaged_at, 0.01) << "state " << k;
  }
  const auto figures = b.FinalFigures();
  EXPECT_EQ(figures.at("autopilot_hold_engagements"), 1.0);
  EXPECT_EQ(figures.at("autopilot_hold_steps"), 81.0);  // step 0 and steps 121..200
  EXPECT_EQ(figures.at("stalls"), 0.0);
  EXPECT_EQ(figures.at("state_to_command_commands"), 120.0);  // commands 0..20 and 200..298
}

// The controller's ladder on its realtime inputs. Every state is answered once, as it arrives,
// with the observer's prediction from the step before completed with the state's own e2; a
// state whose estimate has not come is answered at once with the newest estimate while that is
// fresh (49 ms old, within the 50 ms deadline: TRACKING), in NO_ESTIMATE once it is not
// (52 ms); the state itself 54 ms old, ABORT with no state to answer, and the next state is
// answered in ABORT.
TEST(RealtimeBindings, TheControllerAnswersEachStateOnceWithTheCompletedPrediction) {
  Bench b;
  components::Options o;
  o.config = ShortRealtimeScenario("shipland_rt_controller.yaml");
  components::Component ctrl(topo::kLandingController, o, &b.bus);
  const sim::Scenario& s = ctrl.scenario();
  b.Collect<msg::ControlCommand>(topo::kControlCommand, &b.commands);
  b.Collect<msg::LandingStatus>(topo::kLandingStatus, &b.statuses);
  auto state_out = b.bus.MakeWriter<msg::QuadrotorState>(topo::kQuadrotorState);
  auto vessel_out = b.bus.MakeWriter<msg::VesselState>(topo::kVesselState);
  auto estimate_out = b.bus.MakeWriter<msg::DisturbanceEstimate>(topo::kDisturbanceEstimate);
  Vehicles vehicles(s);
  auto publish_vessel = [&](std::int64_t n) {
    msg::VesselState m = sdds::StateMsgOf(*vehicles.vessel.Output(n));
    vessel_out->Publish(m);
  };
  auto publish_state = [&](std::int64_t n) {
    msg::QuadrotorState m = sdds::StateMsgOf(vehicles.plant.Output(n));
    state_out->Publish(m);
  };
  // Estimate n with its own D_hat and a prediction of step n + 1 that the test can tell apart.
  auto estimate_of = [&](std::int64_t n) {
    sim::EstimateSample e;
    e.k = n;
    e.t_s = sim::StepTime(s, n);
    e.Dhat = core::Vec4::Constant(-0.001 * static_cast<double>(n));
    e.next.base = core::Vec4(0.01, -0.02, 0.03, 0.001) * static_cast<double>(n);
    e.next.gain = core::Vec4(0.3, 0.5, 0.7, 0.9);
    return e;
  };
  auto publish_estimate = [&](std::int64_t n) {
    msg::DisturbanceEstimate m = sdds::EstimateMsgOf(estimate_of(n));
    estimate_out->Publish(m);
  };
  auto mode_of = [&](std::int64_t n) {
    return static_cast<sim::FlightMode>(b.statuses.At(n).flight_mode());
  };
  auto Dhat_of = [&](std::int64_t n) { return sdds::DhatFromMsg(b.statuses.At(n)); };
  int rc = -1;
  auto last_step = [&] {
    b.Set(400 * kMs);
    publish_vessel(s.ControlSteps());
    publish_state(s.ControlSteps());
  };
  Running t{std::thread([&] { rc = components::BindLandingController(ctrl); }), last_step};
  // Nothing is published before the binding's readers exist (the loopback keeps no history).
  ASSERT_TRUE(Eventually([&] {
    return state_out->counters().matched.load() > 0 && vessel_out->counters().matched.load() > 0 &&
           estimate_out->counters().matched.load() > 0;
  }));

  // As the observer publishes it: estimate n - 1 after command n - 1, before state n.
  for (std::int64_t n = 0; n < 100; ++n) {
    b.Set(n * kMs);
    publish_vessel(n);
    if (n > 0) publish_estimate(n - 1);
    publish_state(n);
    ASSERT_TRUE(Eventually([&] { return b.statuses.Has(n); })) << "no LandingStatus " << n;
    ASSERT_EQ(mode_of(n), sim::FlightMode::kTracking) << "step " << n;
    const auto st = b.statuses.At(n);
    if (n == 0) {
      // Before any estimate: the observer's start, D_hat(0) = 0.
      EXPECT_EQ(st.estimate_seq(), sdds::kNoCommandSeq);
      EXPECT_TRUE(Dhat_of(0) == core::Vec4::Zero());
      continue;
    }
    ASSERT_EQ(st.estimate_seq(), static_cast<std::uint64_t>(n - 1));
    const core::Vec4 e2(st.e2()[0], st.e2()[1], st.e2()[2], st.e2()[3]);
    EXPECT_TRUE(Dhat_of(n) == estimate_of(n - 1).next.Complete(e2)) << "step " << n;
  }
  // State 100 without estimate 99, the newest (98, published at 99 ms) 49 ms old: answered at
  // once in TRACKING with estimate 98's own D_hat.
  b.Set(148 * kMs);
  publish_vessel(100);
  publish_state(100);
  ASSERT_TRUE(Eventually([&] { return b.statuses.Has(100); }));
  EXPECT_EQ(mode_of(100), sim::FlightMode::kTracking);
  EXPECT_EQ(b.statuses.At(100).estimate_seq(), 98u);
  EXPECT_TRUE(Dhat_of(100) == estimate_of(98).Dhat);
  // 52 ms: NO_ESTIMATE, the law on the last good estimate decayed (no sample named).
  b.Set(151 * kMs);
  publish_vessel(101);
  publish_state(101);
  ASSERT_TRUE(Eventually([&] { return b.statuses.Has(101); }));
  EXPECT_EQ(mode_of(101), sim::FlightMode::kNoEstimate);
  EXPECT_EQ(b.statuses.At(101).estimate_seq(), sdds::kNoCommandSeq);
  EXPECT_TRUE(b.log->Has("TRACKING -> NO_ESTIMATE at step 101"));
  EXPECT_TRUE(b.log->Has("DisturbanceEstimate stale: age 0.052 s > 0.050 s"));
  // The state 54 ms old, the vessel fresh: ABORT with nothing to answer.
  b.Set(205 * kMs);
  publish_vessel(102);
  ASSERT_TRUE(
      Eventually([&] { return b.log->Has("NO_ESTIMATE -> ABORT with no new QuadrotorState"); }));
  EXPECT_TRUE(b.log->Has("QuadrotorState stale: age 0.054 s > 0.050 s"));
  b.Set(206 * kMs);
  publish_state(102);
  ASSERT_TRUE(Eventually([&] { return b.statuses.Has(102); }));
  EXPECT_EQ(mode_of(102), sim::FlightMode::kAbort) << "a state after a stale one recovers at once";
  // A state published twice is answered once.
  const std::size_t answered = b.statuses.Received();
  EXPECT_EQ(answered, 103u);
  publish_state(102);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(b.statuses.Received(), answered);
  // To the last step, which ends the binding.
  last_step();
  t.thread.join();
  EXPECT_EQ(rc, 0);
  const auto figures = b.FinalFigures();
  EXPECT_EQ(figures.at("mode_transitions"), 2.0);
  // NO_ESTIMATE from the answer at 151 ms to the ABORT at 205 ms; ABORT from then to 400 ms.
  EXPECT_NEAR(figures.at("time_in_NO_ESTIMATE_s"), 0.054, 1e-9);
  EXPECT_NEAR(figures.at("time_in_ABORT_s"), 0.195, 1e-9);
  for (const auto& [seq, m] : b.commands.by_seq) {
    EXPECT_TRUE(std::isfinite(m.U()[0])) << "command " << seq;
  }
}

// The observer on each command as it arrives: the estimate of the state the command answers,
// and a prediction of the next step that, completed with that step's e2, is exactly the
// observer's own estimate of it (the split is one computation, docs/modelling.md M12). A
// command of a state it has stepped is not stepped again. On its own loop (the realtime
// default) and on the middleware's delivering thread (timing.step_on: listener).
class ObserverBinding : public ::testing::TestWithParam<std::string> {};

TEST_P(ObserverBinding, StepsOnEachCommandAndItsPredictionIsItsNextEstimate) {
  Bench b;
  components::Options o;
  const std::string path = ShortRealtimeScenario("shipland_rt_observer_" + GetParam() + ".yaml");
  const std::string text =
      shipland::testing::Replaced(shipland::testing::ReadText(path), "startup_timeout_s: 10.0",
                                  "startup_timeout_s: 10.0\n  step_on: " + GetParam());
  std::ofstream(path) << text;
  o.config = path;
  components::Component observer(topo::kDisturbanceObserver, o, &b.bus);
  const sim::Scenario& s = observer.scenario();
  Collected<msg::DisturbanceEstimate> estimates;
  b.Collect<msg::DisturbanceEstimate>(topo::kDisturbanceEstimate, &estimates);
  auto state_out = b.bus.MakeWriter<msg::QuadrotorState>(topo::kQuadrotorState);
  auto vessel_out = b.bus.MakeWriter<msg::VesselState>(topo::kVesselState);
  auto command_out = b.bus.MakeWriter<msg::ControlCommand>(topo::kControlCommand);
  Vehicles vehicles(s);
  const sim::ControllerRole law(s);
  std::vector<sim::QuadrotorSample> states;
  std::vector<core::VesselKinematics> decks;
  // Step n as the processes publish it; overtaken: the command comes before its state, and
  // between the two the test checks that nothing was stepped.
  std::function<void()> between;
  auto step = [&](std::int64_t n, bool overtaken = false) {
    b.Set(n * kMs);
    const sim::VesselSample v = *vehicles.vessel.Output(n);
    const sim::QuadrotorSample q = vehicles.plant.Output(n);
    msg::VesselState vm = sdds::StateMsgOf(v);
    vessel_out->Publish(vm);
    msg::QuadrotorState qm = sdds::StateMsgOf(q);
    const sim::CommandSample c = law.Step(q, v.kinematics, core::Vec4::Zero());
    msg::ControlCommand cm = sdds::CommandMsgOf(c);
    if (overtaken) {
      command_out->Publish(cm);
      between();
      state_out->Publish(qm);
    } else {
      state_out->Publish(qm);
      command_out->Publish(cm);
    }
    states.push_back(q);
    decks.push_back(v.kinematics);
    vehicles.plant.Advance(n, c.input, n);
    vehicles.vessel.Advance(n);
  };
  int rc = -1;
  auto last_step = [&] {
    for (std::int64_t n = static_cast<std::int64_t>(states.size()); n <= s.ControlSteps(); ++n) {
      step(n);
    }
  };
  Running t{std::thread([&] { rc = components::BindDisturbanceObserver(observer); }), last_step};
  ASSERT_TRUE(Eventually([&] {
    return state_out->counters().matched.load() > 0 && vessel_out->counters().matched.load() > 0 &&
           command_out->counters().matched.load() > 0;
  }));
  // Estimate n names command n, and estimate n - 1's prediction, completed with state n's e2,
  // is estimate n's D_hat.
  auto expect_chained = [&](std::int64_t n) {
    const auto e = sdds::EstimateSampleFromMsg(estimates.At(static_cast<std::uint64_t>(n)));
    EXPECT_EQ(e.next_command_k, n);
    if (n == 0) {
      EXPECT_TRUE(e.Dhat == core::Vec4::Zero());
      return;
    }
    const auto before =
        sdds::EstimateSampleFromMsg(estimates.At(static_cast<std::uint64_t>(n - 1)));
    const core::Vec4 e2 =
        core::ComputeRelative(s.quadrotor, states[static_cast<std::size_t>(n)].state,
                              decks[static_cast<std::size_t>(n)])
            .e2;
    EXPECT_TRUE(before.next.Complete(e2) == e.Dhat) << "step " << n;
  };
  for (std::int64_t n = 0; n < 50; ++n) {
    step(n);
    ASSERT_TRUE(Eventually([&] { return estimates.Has(static_cast<std::uint64_t>(n)); }))
        << "no estimate " << n;
    expect_chained(n);
  }
  // Command 49 again: state 49 is not stepped twice.
  const std::size_t published = estimates.Received();
  msg::ControlCommand again =
      sdds::CommandMsgOf(law.Step(states.back(), decks.back(), core::Vec4::Zero()));
  command_out->Publish(again);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(estimates.Received(), published);
  // Commands 50..52 before their states (a reordering the network may make): each waits for
  // its state, then is stepped with it, and the chain of predictions is unbroken.
  for (std::int64_t n = 50; n < 53; ++n) {
    between = [&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      EXPECT_EQ(estimates.Received(), published + static_cast<std::size_t>(n - 50))
          << "command " << n << " stepped before its state came";
    };
    step(n, true);
    ASSERT_TRUE(Eventually([&] { return estimates.Has(static_cast<std::uint64_t>(n)); }))
        << "command " << n << " was not stepped once its state came";
    expect_chained(n);
  }
  last_step();
  t.thread.join();
  EXPECT_EQ(rc, 0);
}

INSTANTIATE_TEST_SUITE_P(RealtimeBindings, ObserverBinding, ::testing::Values("loop", "listener"),
                         [](const auto& info) { return info.param; });
