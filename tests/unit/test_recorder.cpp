// The recorder's account of a run, over a loopback bus written by the test: the gaps it counts,
// what it refuses and what it marks, what the recording reader finds, and a teardown that hangs.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <stdlib.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <thread>

#include "ShiplandTypes.h"
#include "shipland/dds/loopback.hpp"
#include "shipland/dds/teardown.hpp"
#include "shipland/dds/topics.hpp"
#include "shipland/recording/database.hpp"
#include "shipland/recording/reader.hpp"
#include "shipland/recording/recording.hpp"
#include "shipland/sim/topology.hpp"
#include "text_fixture.hpp"

namespace sdds = shipland::dds;
namespace msg = shipland::msg;
namespace recording = shipland::recording;
namespace topics = shipland::dds::topics;
namespace topo = shipland::sim::topology;

namespace {

constexpr int kSteps = 50;  // horizon 0.05 s at 1 ms

std::string Scenario(const std::string& name) {
  return shipland::testing::PaperWithHorizon("0.05", name);
}

template <typename Sample>
Sample At(std::int64_t k) {
  Sample m{};
  m.stamp().seq(static_cast<std::uint64_t>(k));
  m.stamp().sim_time_s(static_cast<double>(k) * 0.001);
  return m;
}

// Publishes seqs 0 ... kSteps of one topic except those in skip; change alters a sample.
// Returns the writer: while it lives, the recorder stays locked onto it.
template <typename Sample>
std::unique_ptr<sdds::SampleWriter<Sample>> PublishAll(
    sdds::LoopbackBus& bus, const std::string& topic, const std::set<std::int64_t>& skip = {},
    const std::function<void(Sample&)>& change = nullptr) {
  auto w = bus.MakeWriter<Sample>(topic);
  for (std::int64_t k = 0; k <= kSteps; ++k) {
    if (skip.count(k)) continue;
    Sample m = At<Sample>(k);
    if (change) change(m);
    w->Publish(m);
  }
  return w;
}

msg::ComponentStatus Stopped(const std::string& name, const std::string& topic,
                             std::uint64_t published) {
  msg::ComponentStatus s;
  s.component_name(name);
  s.state(msg::STOPPED);
  s.pid(1);
  msg::OutputStatus o;
  o.topic(topic);
  o.published(published);
  o.last_seq(kSteps);
  s.outputs().push_back(o);
  return s;
}

// Starts Record on a thread and returns once the recorder has announced itself (its readers
// exist from then on).
struct RecorderThread {
  RecorderThread(sdds::LoopbackBus& bus, const recording::RecorderOptions& o) {
    std::atomic<bool> up{false};
    auto status = bus.MakeReader<msg::ComponentStatus>(
        topics::kComponentStatus,
        [&](const sdds::Received<msg::ComponentStatus>& r) {
          if (r.sample.component_name().to_string() == topo::kRecorder) up.store(true);
        },
        nullptr);
    // spdlog's registry is made on first use; made here, before the recorder's thread logs,
    // as a process's main does (libspdlog is not instrumented, so ThreadSanitizer cannot see
    // the guard of a first use from two threads at once and reported a race).
    spdlog::default_logger();
    thread = std::thread([this, o] { result = recording::Record(o, stop); });
    for (int i = 0; i < 500 && !up.load(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_TRUE(up.load()) << "the recorder did not announce itself";
  }
  recording::RecordResult Join() {
    thread.join();
    return result;
  }
  std::atomic<bool> stop{false};
  std::thread thread;
  recording::RecordResult result;
};

// A fresh directory /tmp/shipland_recorder_<name> and lockstep recorder options on the bus
// writing its recording.sqlite.
recording::RecorderOptions LockstepOn(sdds::LoopbackBus& bus, const std::string& name,
                                      std::string* dir) {
  *dir = (std::filesystem::temp_directory_path() / ("shipland_recorder_" + name)).string();
  std::filesystem::remove_all(*dir);
  std::filesystem::create_directories(*dir);
  recording::RecorderOptions o;
  o.out = *dir + "/recording.sqlite";
  o.scenario_file = Scenario("shipland_recorder_" + name + ".yaml");
  o.mode = "lockstep";
  o.loopback = &bus;
  return o;
}

}  // namespace

TEST(Recorder, CountsItsGapsKeepsWhatConsumersRefuseMarkedAndRefusesASecondWriter) {
  sdds::LoopbackBus bus;
  std::string dir;
  const recording::RecorderOptions o = LockstepOn(bus, "gaps", &dir);
  RecorderThread rec(bus, o);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto vessel = PublishAll<msg::VesselState>(bus, topics::kVesselState, {10, 11, 12});
  {  // a second writer of VesselState while the first lives: refused, not stored
    auto second = bus.MakeWriter<msg::VesselState>(topics::kVesselState);
    auto m = At<msg::VesselState>(5);
    second->Publish(m);
  }
  PublishAll<msg::QuadrotorState>(bus, topics::kQuadrotorState, {}, [&](msg::QuadrotorState& m) {
    m.p_E_m()[2] = 5.0;
    if (m.stamp().seq() == 20) m.p_E_m()[0] = nan;
  });
  PublishAll<msg::DisturbanceEstimate>(bus, topics::kDisturbanceEstimate);
  PublishAll<msg::ControlCommand>(bus, topics::kControlCommand, {30});
  PublishAll<msg::LandingStatus>(bus, topics::kLandingStatus);
  {
    auto status = bus.MakeWriter<msg::ComponentStatus>(topics::kComponentStatus);
    for (auto s : {Stopped(topo::kVesselMotion, topics::kVesselState, kSteps + 1 - 3),
                   Stopped(topo::kQuadrotorPlant, topics::kQuadrotorState, kSteps + 1),
                   Stopped(topo::kDisturbanceObserver, topics::kDisturbanceEstimate, kSteps + 1),
                   Stopped(topo::kLandingController, topics::kControlCommand, kSteps + 1)}) {
      status->Publish(s);
    }
  }
  const recording::RecordResult r = rec.Join();
  EXPECT_TRUE(r.reached_end);
  EXPECT_TRUE(r.teardown_finished);
  EXPECT_EQ(r.missing.at("vessel_state"), 3);
  EXPECT_EQ(r.missing.at("control_command"), 1);
  EXPECT_EQ(r.missing.at("quadrotor_state"), 0);
  EXPECT_EQ(r.counts.at("vessel_state"), kSteps + 1 - 3);  // the second writer's is not kept
  EXPECT_EQ(r.counts.at("quadrotor_state"), kSteps + 1);   // the NaN one is

  const recording::RecordingReader reader(o.out);
  EXPECT_TRUE(reader.Closed());
  std::map<std::string, recording::TopicCoverage> cov;
  for (const auto& c : reader.Coverage()) cov[c.table] = c;
  ASSERT_EQ(cov.size(), 7u);
  for (const auto& [table, n] : r.missing) EXPECT_EQ(cov[table].missing, n) << table;
  const auto& v = cov["vessel_state"];
  EXPECT_EQ(v.ranges, (std::vector<std::pair<std::int64_t, std::int64_t>>{{10, 12}}));
  EXPECT_EQ(v.refused, 1);
  ASSERT_TRUE(v.published.has_value());
  EXPECT_EQ(*v.published, kSteps + 1 - 3);
  EXPECT_EQ(v.Lost(), 0);  // what is missing was never sent
  const auto& c = cov["control_command"];
  EXPECT_EQ(c.ranges, (std::vector<std::pair<std::int64_t, std::int64_t>>{{30, 30}}));
  EXPECT_EQ(c.Lost(), 1);  // its writer says it sent every step
  EXPECT_EQ(cov["quadrotor_state"].invalid, 1);

  const auto nf = reader.NonFiniteSamples();
  ASSERT_EQ(nf.size(), 1u);
  EXPECT_EQ(nf[0].table, "quadrotor_state");
  EXPECT_EQ(nf[0].samples, 1);
  EXPECT_EQ(nf[0].first_seq, 20);
  EXPECT_EQ(nf[0].first_fields, "p_E_m_0");

  const auto exported = recording::Export(o.out, dir + "/csv", true);
  EXPECT_FALSE(exported.summary.finite);
  EXPECT_EQ(exported.missing, 3 + 3 + 1);  // vessel_truth comes with VesselState
  EXPECT_EQ(exported.lost, 1);
  bool warning = false;
  const auto lines = recording::ExportReport(exported, &warning);
  EXPECT_TRUE(warning);
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  EXPECT_NE(text.find("shipland/vessel_state misses 3 of seqs 0-50 (10-12); its writer published "
                      "48 of seqs 0-50: 0 lost on the way, 3 never published"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("shipland/control_command misses 1 of seqs 0-50 (30); its writer published "
                      "51 of seqs 0-50: 1 lost on the way"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("first at shipland/quadrotor_state seq 20 (t = 0.020 s): p_E_m_0"),
            std::string::npos)
      << text;
  // The refused table is exported with the rest.
  EXPECT_TRUE(std::filesystem::exists(dir + "/csv/refused.csv"));
}

TEST(Recorder, AHungTeardownEndsWithinItsBoundWithTheFileClosed) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / "shipland_recorder_hang").string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // The bus outlives the test: the abandoned teardown thread keeps its readers.
  auto* bus = new sdds::LoopbackBus;
  recording::RecorderOptions o;
  o.out = dir + "/recording.sqlite";
  o.scenario_file = Scenario("shipland_recorder_hang.yaml");
  o.mode = "lockstep";
  o.loopback = bus;
  o.teardown_bound_s = 0.3;
  setenv("SHIPLAND_TEST_HANG_TEARDOWN", "recorder", 1);
  RecorderThread rec(*bus, o);
  PublishAll<msg::VesselState>(*bus, topics::kVesselState);
  rec.stop.store(true);
  const auto begin = std::chrono::steady_clock::now();
  const recording::RecordResult r = rec.Join();
  const double took_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  unsetenv("SHIPLAND_TEST_HANG_TEARDOWN");
  EXPECT_FALSE(r.teardown_finished);
  // Bounded: without the watchdog Join would never return (the bound is 0.3 s; a minute is
  // only a guard against a hung test).
  EXPECT_LT(took_s, 60.0);
  const recording::RecordingReader reader(o.out);
  EXPECT_TRUE(reader.Closed());
  EXPECT_EQ(reader.CountSamples().at("vessel_state"), kSteps + 1);
}

TEST(Teardown, FinishesOrIsLeftBehindAtItsBound) {
  bool ran = false;
  EXPECT_TRUE(sdds::TearDownWithin("unit_test", 5.0, [&] { ran = true; }));
  EXPECT_TRUE(ran);
  setenv("SHIPLAND_TEST_HANG_TEARDOWN", "other,unit_test", 1);
  EXPECT_FALSE(sdds::TearDownWithin("unit_test", 0.1, [] {}));
  EXPECT_TRUE(sdds::TearDownWithin("not_named", 5.0, [] {}));
  unsetenv("SHIPLAND_TEST_HANG_TEARDOWN");
}

// A Touchdown event is taken only where the plant's states bear it out: a second writer's
// Touchdown before the gear is on the deck (a forgery) is recorded but not taken, the plant's
// at the first state on the deck is.
TEST(Recorder, ATouchdownTheStatesDoNotBearOutIsNotTaken) {
  sdds::LoopbackBus bus;
  std::string dir;
  const recording::RecorderOptions o = LockstepOn(bus, "touchdown", &dir);
  RecorderThread rec(bus, o);
  const auto vessel = PublishAll<msg::VesselState>(bus, topics::kVesselState);
  const auto quad =
      PublishAll<msg::QuadrotorState>(bus, topics::kQuadrotorState, {}, [](msg::QuadrotorState& m) {
        m.p_E_m()[2] = 0.2;
        m.on_deck(m.stamp().seq() >= 30);
      });
  PublishAll<msg::DisturbanceEstimate>(bus, topics::kDisturbanceEstimate);
  PublishAll<msg::ControlCommand>(bus, topics::kControlCommand);
  PublishAll<msg::LandingStatus>(bus, topics::kLandingStatus);
  auto touchdown = [](std::uint64_t seq) {
    msg::Touchdown t;
    t.seq(seq);
    t.sim_time_s(static_cast<double>(seq) * 0.001 - 0.001);
    t.sink_speed_mps(0.3);
    t.within_limits(true);
    return t;
  };
  msg::Touchdown forged = touchdown(10), genuine = touchdown(30);
  bus.MakeWriter<msg::Touchdown>(topics::kTouchdown)->Publish(forged);
  bus.MakeWriter<msg::Touchdown>(topics::kTouchdown)->Publish(genuine);  // the plant's
  {
    auto status = bus.MakeWriter<msg::ComponentStatus>(topics::kComponentStatus);
    for (auto s : {Stopped(topo::kVesselMotion, topics::kVesselState, kSteps + 1),
                   Stopped(topo::kQuadrotorPlant, topics::kQuadrotorState, kSteps + 1),
                   Stopped(topo::kDisturbanceObserver, topics::kDisturbanceEstimate, kSteps + 1),
                   Stopped(topo::kLandingController, topics::kControlCommand, kSteps + 1)}) {
      status->Publish(s);
    }
  }
  EXPECT_TRUE(rec.Join().reached_end);
  EXPECT_EQ(recording::RecordingReader(o.out).Touchdowns().size(), 2u) << "both are recorded";
  std::vector<std::string> unmatched;
  const auto t = recording::FirstTouchdown(o.out, &unmatched);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->k, 30);
  ASSERT_EQ(unmatched.size(), 1u);
  EXPECT_NE(unmatched[0].find("a Touchdown at seq 10 (t = 0.009 s) that the plant's states do not "
                              "bear out (on the deck from seq 30): not taken"),
            std::string::npos)
      << unmatched[0];
}
