// The component runtime, the recorder and the monitor's aggregation without processes: the
// four role bindings run as threads of this test over a loopback bus (dds/loopback.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "ShiplandTypes.h"
#include "shipland/components/bindings.hpp"
#include "shipland/components/state_transfer.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/loopback.hpp"
#include "shipland/recording/database.hpp"
#include "shipland/recording/reader.hpp"
#include "shipland/recording/recording.hpp"
#include "shipland/sim/simulator.hpp"
#include "shipland/sim/topology.hpp"
#include "text_fixture.hpp"

namespace components = shipland::components;
namespace config = shipland::config;
namespace sdds = shipland::dds;
namespace msg = shipland::msg;
namespace recording = shipland::recording;
namespace sim = shipland::sim;
namespace topo = shipland::sim::topology;

namespace {

using shipland::testing::PaperWithHorizon;

struct FourRun {
  std::vector<int> exit_codes;
};

// The four bindings, each in a thread of its own, on one bus, until they return.
FourRun RunFour(sdds::LoopbackBus& bus, const components::Options& o) {
  FourRun r;
  r.exit_codes.assign(4, -1);
  std::vector<std::unique_ptr<components::Component>> comps;
  for (const auto& name : topo::RoleNames()) {
    comps.push_back(std::make_unique<components::Component>(name, o, &bus));
  }
  const components::ReplayOverrides none;
  std::vector<std::thread> threads;
  threads.emplace_back([&] { r.exit_codes[0] = components::BindVesselMotion(*comps[0], none); });
  threads.emplace_back([&] { r.exit_codes[1] = components::BindQuadrotorPlant(*comps[1]); });
  threads.emplace_back([&] { r.exit_codes[2] = components::BindDisturbanceObserver(*comps[2]); });
  threads.emplace_back([&] { r.exit_codes[3] = components::BindLandingController(*comps[3]); });
  for (auto& t : threads) t.join();
  return r;
}

TEST(Runtime, FourBindingsOverLoopbackInLockstepEqualTheSimulatorBitForBit) {
  const std::string scenario = PaperWithHorizon("0.5", "shipland_runtime_lockstep.yaml");
  components::Options o;
  o.config = scenario;
  o.mode = "lockstep";
  sdds::LoopbackBus bus;
  std::vector<msg::ControlCommand> commands;
  std::vector<msg::ComponentStatus> statuses;
  std::mutex m;
  auto cmd_reader = bus.MakeReader<msg::ControlCommand>(
      topo::kControlCommand,
      [&](const sdds::Received<msg::ControlCommand>& r) {
        std::lock_guard<std::mutex> lock(m);
        commands.push_back(r.sample);
      },
      nullptr);
  auto status_reader = bus.MakeReader<msg::ComponentStatus>(
      topo::kComponentStatus,
      [&](const sdds::Received<msg::ComponentStatus>& r) {
        std::lock_guard<std::mutex> lock(m);
        statuses.push_back(r.sample);
      },
      nullptr);
  const FourRun r = RunFour(bus, o);
  EXPECT_EQ(r.exit_codes, std::vector<int>({0, 0, 0, 0}));

  sim::Simulator simulator(config::LoadScenarioFile(scenario).scenario);
  ASSERT_EQ(static_cast<std::int64_t>(commands.size()), simulator.control_steps() + 1);
  for (std::size_t k = 0; k < commands.size(); ++k) {
    if (k > 0) simulator.Advance();
    ASSERT_EQ(commands[k].stamp().seq(), k);
    const auto c = sdds::ControlOutputFromMsg(commands[k]);
    ASSERT_TRUE(c.U == simulator.record().control.U) << "step " << k;
    ASSERT_TRUE(c.U0 == simulator.record().control.U0) << "step " << k;
  }
  // Every component said it stopped, with the scenario's digest; the plant gave its figures.
  int stopped = 0;
  for (const auto& s : statuses) {
    EXPECT_EQ(s.scenario_digest(), config::LoadScenarioFile(scenario).digest);
    if (s.state() != msg::STOPPED) continue;
    ++stopped;
    if (s.component_name() == topo::kQuadrotorPlant) {
      ASSERT_FALSE(s.figures().empty());
      EXPECT_EQ(s.figures()[0].name(), "state_to_command_commands");
      EXPECT_EQ(s.figures()[0].value(), 500.0);
    }
  }
  EXPECT_EQ(stopped, 4);
}

// A lockstep run of the four bindings with the recorder, over the loopback bus; the recorder
// subscribes first, like `shipland launch` starts it first.
struct RecordedRun {
  std::string scenario, recording;
  std::filesystem::path dir;
  FourRun run;
  std::map<std::string, std::int64_t> counts;
};
RecordedRun RecordRun(const std::string& horizon, const std::string& name) {
  RecordedRun out;
  out.scenario = PaperWithHorizon(horizon, name + ".yaml");
  out.dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(out.dir);
  std::filesystem::create_directories(out.dir);
  sdds::LoopbackBus bus;
  recording::RecorderOptions ro;
  ro.out = (out.dir / "recording.sqlite").string();
  ro.scenario_file = out.scenario;
  ro.mode = "lockstep";
  ro.loopback = &bus;
  std::atomic<bool> stop{false};
  std::thread recorder([&] { out.counts = recording::Record(ro, stop).counts; });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  components::Options o;
  o.config = out.scenario;
  o.mode = "lockstep";
  o.with_recorder = true;
  out.run = RunFour(bus, o);
  recorder.join();
  out.recording = ro.out;
  return out;
}

TEST(Runtime, TheRecorderOverLoopbackKeepsEveryStepAndItsExportEqualsTheSimulator) {
  const RecordedRun rr = RecordRun("0.3", "shipland_runtime_record");
  const FourRun& r = rr.run;
  const auto& counts = rr.counts;
  const auto& dir = rr.dir;
  const std::string& scenario = rr.scenario;
  EXPECT_EQ(r.exit_codes, std::vector<int>({0, 0, 0, 0}));
  for (const auto& [table, n] : counts) EXPECT_EQ(n, 301) << table;
  EXPECT_EQ(counts.size(), 7u);

  const auto result = recording::Export(rr.recording, (dir / "csv").string(), true);
  EXPECT_EQ(result.rows, 301);
  sim::Simulator simulator(config::LoadScenarioFile(scenario).scenario);
  const recording::RecordingReader rec(rr.recording);
  const auto cmds = rec.Samples<msg::ControlCommand>();
  ASSERT_EQ(cmds.size(), 301u);
  for (const auto& [k, c] : cmds) {
    if (k > 0) simulator.Advance();
    ASSERT_TRUE(sdds::ControlOutputFromMsg(c).U == simulator.record().control.U) << "step " << k;
  }
  // The statuses are stored with their text, the digest and the figures.
  bool plant_figures = false;
  std::set<std::string> components;
  for (const auto& s : rec.ComponentStatuses()) {
    components.insert(s.component);
    if (s.component == topo::kQuadrotorPlant && s.figures.count("state_to_command_p50_us")) {
      plant_figures = true;
    }
    EXPECT_EQ(s.scenario_digest, config::LoadScenarioFile(scenario).digest);
  }
  EXPECT_TRUE(plant_figures);
  EXPECT_EQ(components,
            std::set<std::string>({"vessel_motion", "quadrotor_plant", "disturbance_observer",
                                   "landing_controller", "recorder"}));
  // The per-topic export keeps text as text.
  std::ifstream status_csv(dir / "csv" / "component_status.csv");
  std::string header, row;
  std::getline(status_csv, header);
  std::getline(status_csv, row);
  EXPECT_NE(header.find("component,host"), std::string::npos) << header;
  EXPECT_TRUE(row.find(",vessel_motion,") != std::string::npos ||
              row.find(",quadrotor_plant,") != std::string::npos ||
              row.find(",recorder,") != std::string::npos ||
              row.find(",disturbance_observer,") != std::string::npos ||
              row.find(",landing_controller,") != std::string::npos)
      << row;
}

TEST(Runtime, AComponentWhosePeersNeverComeGivesUpNamingThem) {
  const std::string scenario = PaperWithHorizon("0.1", "shipland_runtime_alone.yaml");
  components::Options o;
  o.config = scenario;
  o.mode = "lockstep";
  o.startup_timeout_s = 0.3;
  sdds::LoopbackBus bus;
  components::Component c(topo::kLandingController, o, &bus);
  EXPECT_EQ(components::BindLandingController(c), 1);
}

// A restarted controller whose rejoin comes after the run's last step (its handshakes took
// longer than the run had left): it takes the state of that step, says nothing is left to
// compute, publishes nothing and ends with exit 0, not as a failed rejoin.
TEST(Runtime, ARejoinerThatFindsTheRunAtItsLastStepEndsWithNothingToCompute) {
  const std::string scenario = PaperWithHorizon("0.1", "shipland_runtime_rejoin_end.yaml");
  components::Options o;
  o.config = scenario;
  o.mode = "lockstep";
  o.standby = topo::kLandingController;
  o.restart = topo::kLandingController;
  o.rejoin = true;
  o.startup_timeout_s = 2.0;
  sdds::LoopbackBus bus;
  // Its peers: a writer of each input, readers of each output; none of them publishes.
  auto q = bus.MakeWriter<msg::QuadrotorState>(topo::kQuadrotorState);
  auto v = bus.MakeWriter<msg::VesselState>(topo::kVesselState);
  auto e = bus.MakeWriter<msg::DisturbanceEstimate>(topo::kDisturbanceEstimate);
  std::atomic<int> published{0};
  std::vector<std::unique_ptr<sdds::SampleReader<msg::ControlCommand>>> commands;
  std::vector<std::unique_ptr<sdds::SampleReader<msg::LandingStatus>>> statuses;
  for (int i = 0; i < 4; ++i) {
    commands.push_back(bus.MakeReader<msg::ControlCommand>(
        topo::kControlCommand, [&](const sdds::Received<msg::ControlCommand>&) { ++published; },
        nullptr));
    statuses.push_back(bus.MakeReader<msg::LandingStatus>(
        topo::kLandingStatus, [&](const sdds::Received<msg::LandingStatus>&) { ++published; },
        nullptr));
  }
  components::Component c(topo::kLandingController, o, &bus);
  // The other instance offers the state of the last step (100).
  sdds::Transport other_t(bus);
  other_t.set_instance(1);
  components::StateTransfer other(other_t, topo::kLandingController, 1, c.config().digest,
                                  c.scenario(), c.config().standby, true, true, false);
  sim::ControllerRole role(c.scenario());
  other.Bind(role);
  other.Offer(c.steps());
  EXPECT_EQ(components::BindLandingController(c), 0);
  EXPECT_EQ(published.load(), 0);
}

TEST(Runtime, ABindingThatReadsATopicTheTopologyDoesNotDeclareIsRefused) {
  const std::string scenario = PaperWithHorizon("0.1", "shipland_runtime_refused.yaml");
  components::Options o;
  o.config = scenario;
  o.mode = "realtime";
  sdds::LoopbackBus bus;
  components::Component vessel(topo::kVesselMotion, o, &bus);
  EXPECT_THROW(vessel.In<msg::ControlCommandPubSubType>(topo::kControlCommand), std::logic_error);
  EXPECT_THROW(vessel.Out<msg::ControlCommandPubSubType>(topo::kControlCommand), std::logic_error);
  // Outputs declared but never bound are refused at Start.
  EXPECT_THROW(vessel.Start(), std::logic_error);
  EXPECT_THROW(components::Component("autopilot", o, &bus), std::invalid_argument);
}

// An input's reader is deleted before what its listener fills: a writer publishing while the
// component goes away reaches nothing destroyed (run under the sanitizers in CI).
TEST(Runtime, AComponentDestroyedWhileItsInputsArePublishedReachesNothingDestroyed) {
  const std::string scenario = PaperWithHorizon("0.1", "shipland_runtime_lifetime.yaml");
  components::Options o;
  o.config = scenario;
  o.mode = "realtime";
  sdds::LoopbackBus bus;
  auto writer = bus.MakeWriter<msg::QuadrotorState>(topo::kQuadrotorState);
  std::atomic<bool> done{false};
  std::thread publisher([&] {
    msg::QuadrotorState q;
    // Steps of the 0.1 s horizon over and over: each new reader accepts its first.
    for (std::uint64_t n = 0; !done.load(); ++n) {
      const std::uint64_t k = n % 100;
      sdds::StampNow(q.stamp(), k, 0.001 * static_cast<double>(k));
      writer->Publish(q);
    }
  });
  for (int i = 0; i < 20; ++i) {
    auto c = std::make_unique<components::Component>(topo::kLandingController, o, &bus);
    auto& in = c->In<msg::QuadrotorStatePubSubType>(topo::kQuadrotorState);
    for (int w = 0; w < 2000 && in.LatestSeq() < 0; ++w) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    EXPECT_GE(in.LatestSeq(), 0);  // the input was being fed when it went away
    c.reset();
  }
  done.store(true);
  publisher.join();
}

}  // namespace

namespace {

void Sql(const std::string& db, const std::string& sql) {
  recording::Database d(db, true);
  d.Exec(sql);
}

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(Export, KeepsTextNanNullAndLargeIntegersCellForCell) {
  const std::string db = RecordRun("0.05", "shipland_export_cells").recording;
  Sql(db,
      "DELETE FROM component_status; INSERT INTO component_status VALUES("
      "9223372036854775807, 'a, b \"quoted\"', NULL, -9223372036854775808, 'running', 0, "
      "18446744073709551, 0, 0.1, '[]', '00ff', '{}', '[{\"topic\": \"t\"}]')");
  const auto csv = std::filesystem::path(db).parent_path() / "csv";
  recording::Export(db, csv.string(), true);
  const auto rows = ReadCsv((csv / "component_status.csv").string());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0][0], "receive_system_ns");
  const std::vector<std::string> want = {"9223372036854775807",
                                         "a, b \"quoted\"",
                                         "nan",
                                         "-9223372036854775808",
                                         "running",
                                         "0",
                                         "18446744073709551",
                                         "0",
                                         "0.1",
                                         "[]",
                                         "00ff",
                                         "{}",
                                         "[{\"topic\": \"t\"}]"};
  EXPECT_EQ(rows[1], want);
  // A NaN in a per-step table (SQLite keeps it as NULL) is written as nan, not 0.
  Sql(db, "UPDATE vessel_state SET z2_m = NULL WHERE seq = 3");
  recording::Export(db, csv.string(), true);
  const auto vessel = ReadCsv((csv / "vessel_state.csv").string());
  const auto col = std::find(vessel[0].begin(), vessel[0].end(), "z2_m") - vessel[0].begin();
  EXPECT_EQ(vessel[4][static_cast<std::size_t>(col)], "nan");
}

TEST(Export, LeavesOutAStepWhoseControllerUsedASampleTheRecordingLacks) {
  const std::string db = RecordRun("0.1", "shipland_export_left_out").recording;
  const auto csv = std::filesystem::path(db).parent_path() / "csv";
  // The recorder lost VesselState 40 and DisturbanceEstimate 70 on the way.
  Sql(db,
      "DELETE FROM vessel_state WHERE seq = 40; DELETE FROM disturbance_estimate WHERE seq = 70");
  const recording::RecordingReader rec(db);
  std::set<std::int64_t> gone;
  for (const auto& [k, ls] : rec.Samples<msg::LandingStatus>()) {
    if (ls.vessel_seq() == 40 || ls.estimate_seq() == 70) gone.insert(k);
  }
  ASSERT_FALSE(gone.empty());
  const auto result = recording::Export(db, csv.string(), false);
  EXPECT_EQ(result.rows, 101 - static_cast<std::int64_t>(gone.size()));
  EXPECT_EQ(result.left_out_vessel + result.left_out_estimate,
            static_cast<std::int64_t>(gone.size()));
  EXPECT_GE(result.left_out_vessel, 1);
  EXPECT_GE(result.left_out_estimate, 1);
  // Not paired with a neighbour: the steps are not in the trajectory at all.
  const auto rows = ReadCsv((csv / "trajectory.csv").string());
  const auto k_col = std::find(rows[0].begin(), rows[0].end(), "k") - rows[0].begin();
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto k = static_cast<std::int64_t>(std::stod(rows[r][static_cast<std::size_t>(k_col)]));
    EXPECT_EQ(gone.count(k), 0u) << "step " << k << " is in the trajectory";
  }
  bool warning = false;
  std::string text;
  for (const auto& line : recording::ExportReport(result, &warning)) text += line + "\n";
  EXPECT_TRUE(warning);
  EXPECT_NE(text.find("trajectory: " + std::to_string(gone.size()) + " steps left out"),
            std::string::npos)
      << text;
  std::ifstream summary(csv / "summary.json");
  std::stringstream j;
  j << summary.rdbuf();
  EXPECT_NE(j.str().find("\"steps_left_out\""), std::string::npos);
  // The vessel's final status lost too (a recorder killed before it): the gap's cause is not
  // made up from an older status.
  Sql(db, "DELETE FROM component_status WHERE component = 'vessel_motion' AND state = 'stopped'");
  text.clear();
  for (const auto& line :
       recording::ExportReport(recording::Export(db, csv.string(), false), &warning)) {
    text += line + "\n";
  }
  EXPECT_NE(text.find("shipland/vessel_state misses 1 of seqs 0-100 (40); its writer's newest "
                      "recorded ComponentStatus is from before seq 100"),
            std::string::npos)
      << text;
}

TEST(Export, WritesNothingOutsideItsFolderWhateverTheRecordingNames) {
  const std::string db = RecordRun("0.05", "shipland_export_escape").recording;
  const auto dir = std::filesystem::path(db).parent_path();
  Sql(db,
      "CREATE TABLE \"../x\"(seq INTEGER); INSERT INTO topics VALUES("
      "'shipland/x', '../x', 'x', '')");
  std::filesystem::remove(dir / "x.csv");
  recording::Export(db, (dir / "csv").string(), true);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "csv" / "vessel_state.csv"));
  const recording::RecordingReader rec(db);
  EXPECT_THROW(rec.WriteTableCsv("../x", (dir / "y.csv").string()), recording::RecordingError);
  EXPECT_FALSE(std::filesystem::exists(dir / "y.csv"));
}

}  // namespace
