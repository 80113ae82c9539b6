// The launch plan: what `shipland launch` starts where, decided before anything runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "shipland/launch/plan.hpp"
#include "shipland/launch/process.hpp"

namespace launch = shipland::launch;

namespace {

const std::string kSource = SHIPLAND_SOURCE_DIR;

bool Has(const std::vector<std::string>& argv, const std::string& a, const std::string& b) {
  for (std::size_t i = 0; i + 1 < argv.size(); ++i) {
    if (argv[i] == a && argv[i + 1] == b) return true;
  }
  return false;
}

TEST(LaunchPlan, OneHostRunsTheRecorderFirstAndTheFourComponents) {
  launch::Request r;
  r.scenario = kSource + "/configs/paper.yaml";
  r.out = "/tmp/shipland_plan";
  const launch::Plan p = launch::MakePlan(r);
  EXPECT_EQ(p.mode, shipland::sim::TimingMode::kLockstep);
  EXPECT_EQ(p.steps, 60000);
  EXPECT_FALSE(p.deployed);
  EXPECT_TRUE(p.record_here);
  EXPECT_TRUE(p.remote.empty());
  EXPECT_EQ(p.domain, -1);  // a free one, claimed at launch
  EXPECT_TRUE(p.host_profiles.empty());
  const auto procs = launch::Processes(p, r, 17, "/opt/bin");
  ASSERT_EQ(procs.size(), 5u);
  EXPECT_EQ(procs[0].name, "recorder");
  EXPECT_EQ(procs[0].argv[0], "/opt/bin/shipland");
  EXPECT_TRUE(Has(procs[0].argv, "--out", "/tmp/shipland_plan/recording.sqlite"));
  EXPECT_EQ(procs[1].name, "vessel_motion");
  EXPECT_EQ(procs[4].name, "landing_controller");
  for (std::size_t i = 1; i < procs.size(); ++i) {
    EXPECT_TRUE(Has(procs[i].argv, "--domain", "17"));
    EXPECT_TRUE(Has(procs[i].argv, "--mode", "lockstep"));
    EXPECT_NE(std::find(procs[i].argv.begin(), procs[i].argv.end(), "--with-recorder"),
              procs[i].argv.end());
    EXPECT_EQ(std::find(procs[i].argv.begin(), procs[i].argv.end(), "--host-name"),
              procs[i].argv.end());
    EXPECT_EQ(procs[i].log_path, "/tmp/shipland_plan/logs/" + procs[i].name + ".log");
  }
}

TEST(LaunchPlan, ReplayOptionsGoToTheVesselAlone) {
  launch::Request r;
  r.scenario = kSource + "/configs/paper.yaml";
  r.mode = "realtime";
  r.vessel_replay = kSource + "/configs/vessel_jonswap_hs0.2_tp8.csv";
  r.rate = 2.0;
  r.loop = true;
  const launch::Plan p = launch::MakePlan(r);
  EXPECT_EQ(p.mode, shipland::sim::TimingMode::kRealtime);
  for (const auto& proc : launch::Processes(p, r, 3, "/b")) {
    const bool vessel = proc.name == "vessel_motion";
    EXPECT_EQ(Has(proc.argv, "--rate", "2"), vessel) << proc.name;
    EXPECT_EQ(Has(proc.argv, "--at-end", "loop"), vessel) << proc.name;
    EXPECT_EQ(Has(proc.argv, "--replay", r.vessel_replay), vessel) << proc.name;
  }
}

TEST(LaunchPlan, EachHostOfShipAirRunsItsPartAndWaitsForTheOther) {
  launch::Request r;
  r.scenario = kSource + "/configs/paper.yaml";
  r.deploy = kSource + "/deploy/ship-air.yaml";
  r.host = "ship";
  const launch::Plan ship = launch::MakePlan(r);
  EXPECT_EQ(ship.local, std::vector<std::string>{"vessel_motion"});
  EXPECT_EQ(ship.remote.size(), 3u);
  EXPECT_FALSE(ship.record_here);
  EXPECT_EQ(ship.domain, 42);
  EXPECT_FALSE(ship.host_profiles.empty());  // a deployed host writes its own
  const auto procs = launch::Processes(ship, r, ship.domain, "/b");
  ASSERT_EQ(procs.size(), 1u);
  EXPECT_TRUE(Has(procs[0].argv, "--host-name", "ship"));
  EXPECT_TRUE(Has(procs[0].argv, "--startup-timeout", "70"));  // scenario's 10 s + peer 60 s
  EXPECT_EQ(ship.Where("landing_controller"), "landing_controller on air (10.77.0.2)");
  r.host = "air";
  const launch::Plan air = launch::MakePlan(r);
  EXPECT_TRUE(air.record_here);
  EXPECT_EQ(air.remote, std::vector<std::string>{"vessel_motion"});
  const auto air_procs = launch::Processes(air, r, air.domain, "/b");
  EXPECT_EQ(air_procs.size(), 4u);
  EXPECT_TRUE(Has(air_procs[0].argv, "--host-name", "air"));  // the recorder
}

TEST(LaunchPlan, WhatCannotRunIsRefusedBeforeAnythingStarts) {
  launch::Request r;
  r.scenario = kSource + "/configs/paper.yaml";
  r.deploy = kSource + "/deploy/ship-air.yaml";
  EXPECT_THROW(launch::MakePlan(r), launch::PlanError);  // two hosts: which is this one?
  r.host = "dock";
  try {
    launch::MakePlan(r);
    ADD_FAILURE() << "an unknown host was accepted";
  } catch (const launch::PlanError& e) {
    EXPECT_NE(std::string(e.what()).find("--host dock: not a host of"), std::string::npos);
  }
  // Several hosts without a domain.
  std::ifstream in(r.deploy);
  std::stringstream text;
  text << in.rdbuf();
  std::string manifest = text.str();
  const auto at = manifest.find("domain: 42");
  ASSERT_NE(at, std::string::npos);
  manifest.erase(at, std::string("domain: 42").size());
  const auto path = std::filesystem::temp_directory_path() / "shipland_no_domain.yaml";
  std::ofstream(path) << manifest;
  r.deploy = path.string();
  r.host = "air";
  try {
    launch::MakePlan(r);
    ADD_FAILURE() << "two hosts without a domain were accepted";
  } catch (const launch::PlanError& e) {
    EXPECT_NE(std::string(e.what()).find("must agree on a DDS domain"), std::string::npos);
  }
  r.domain = 9;
  EXPECT_EQ(launch::MakePlan(r).domain, 9);
  r = launch::Request{};
  r.scenario = kSource + "/configs/none.yaml";
  EXPECT_THROW(launch::MakePlan(r), launch::PlanError);
}

TEST(LastErrorOf, TheChildsLastErrorLineOrItsUncaughtException) {
  const auto path = std::filesystem::temp_directory_path() / "shipland_last_error.log";
  launch::Child c;
  c.name = "vessel_motion";
  c.log_path = path.string();
  std::ofstream(path) << "[12:00:00.001] [vessel_motion] [info] lockstep mode\n"
                      << "[12:00:00.002] [vessel_motion] [error] vessel_motion: first\n"
                      << "[12:00:00.003] [vessel_motion] [error] log.csv:4: column 1 bad\n";
  EXPECT_EQ(launch::LastErrorOf(c), ": log.csv:4: column 1 bad");
  std::ofstream(path) << "[12:00:00.001] [vessel_motion] [info] lockstep mode\n"
                      << "terminate called after throwing an instance of 'std::runtime_error'\n"
                      << "  what():  owner died\n";
  EXPECT_EQ(launch::LastErrorOf(c),
            ": terminate called after throwing an instance of 'std::runtime_error':  owner died");
  std::ofstream(path) << "[12:00:00.001] [vessel_motion] [info] done\n";
  EXPECT_EQ(launch::LastErrorOf(c), "");
}

}  // namespace

namespace {

// A fault schedule file of its own for one test.
std::string FaultsFile(const std::string& name, const std::string& yaml) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << yaml;
  return path.string();
}

std::string PlanErrorOf(const launch::Request& r) {
  try {
    launch::MakePlan(r);
  } catch (const launch::PlanError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// --standby: each named component twice, the second as instance 1 under NAME#standby with its
// own log; every process (the recorder too) told the list; a kill in lockstep allowed only for a
// component that has a standby, a #standby target only where there is one.
TEST(LaunchPlan, AStandbyIsItsComponentAgainAsInstanceOne) {
  launch::Request r;
  r.scenario = kSource + "/configs/paper.yaml";
  r.out = "/tmp/shipland_plan";
  r.standby = "landing_controller,disturbance_observer";
  const launch::Plan p = launch::MakePlan(r);
  const auto procs = launch::Processes(p, r, 17, "/opt/bin");
  std::vector<std::string> names;
  for (const auto& s : procs) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"recorder", "vessel_motion", "quadrotor_plant",
                                             "disturbance_observer", "disturbance_observer#standby",
                                             "landing_controller", "landing_controller#standby"}));
  for (const auto& s : procs) {
    EXPECT_TRUE(Has(s.argv, "--standby", "landing_controller,disturbance_observer")) << s.name;
    EXPECT_EQ(Has(s.argv, "--instance", "1"), s.name.find("#standby") != std::string::npos)
        << s.name;
  }
  EXPECT_EQ(procs[6].log_path, "/tmp/shipland_plan/logs/landing_controller.standby.log");
  EXPECT_EQ(procs[6].argv[0], "/opt/bin/landing_controller");
  EXPECT_TRUE(p.IsLocal("landing_controller#standby"));

  r.faults_file = FaultsFile("shipland_kill.yaml",
                             "faults:\n  - {kind: kill, target: landing_controller, at_s: 1}\n");
  EXPECT_EQ(PlanErrorOf(r), "");  // lockstep, with a standby
  r.standby = "disturbance_observer";
  EXPECT_NE(PlanErrorOf(r).find("in lockstep a killed component stalls the run unless it has a "
                                "standby (--standby landing_controller)"),
            std::string::npos)
      << PlanErrorOf(r);
  r.faults_file = FaultsFile(
      "shipland_freeze.yaml",
      "faults:\n  - {kind: freeze, target: disturbance_observer, at_s: 1, duration_s: 1}\n");
  EXPECT_NE(PlanErrorOf(r).find("freeze applies to realtime runs"), std::string::npos);
  r.mode = "realtime";
  EXPECT_EQ(PlanErrorOf(r), "");
  r.faults_file =
      FaultsFile("shipland_kill_standby.yaml",
                 "faults:\n  - {kind: kill, target: landing_controller#standby, at_s: 1}\n");
  EXPECT_NE(PlanErrorOf(r).find("landing_controller runs no standby in this run"),
            std::string::npos);
  r.faults_file.clear();
  r.standby = "vessel_motion";
  EXPECT_NE(PlanErrorOf(r).find("a standby vessel_motion runs in lockstep only"),
            std::string::npos);
}

// A manifest may place a standby on a host of its own: that host runs it alone and the
// component's host watches it as another host's; the standby runs without --standby.
TEST(LaunchPlan, AManifestPlacesAStandbyOnAHostOfItsOwn) {
  std::ifstream in(kSource + "/deploy/ship-air.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const auto path = std::filesystem::temp_directory_path() / "shipland_standby_host.yaml";
  std::ofstream(path) << text.str() << "  landing_controller#standby: ship\n";
  launch::Request r;
  r.scenario = kSource + "/configs/paper.yaml";
  r.deploy = path.string();
  r.host = "ship";
  const launch::Plan ship = launch::MakePlan(r);
  EXPECT_TRUE(ship.scenario.standby.Has("landing_controller"));
  std::vector<std::string> names;
  for (const auto& s : launch::Processes(ship, r, 42, "/opt/bin")) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"vessel_motion", "landing_controller#standby"}));
  r.host = "air";
  const launch::Plan air = launch::MakePlan(r);
  names.clear();
  for (const auto& s : launch::Processes(air, r, 42, "/opt/bin")) names.push_back(s.name);
  EXPECT_EQ(std::count(names.begin(), names.end(), "landing_controller#standby"), 0);
  EXPECT_NE(std::find(air.remote.begin(), air.remote.end(), "landing_controller#standby"),
            air.remote.end());
  std::ofstream(path) << text.str() << "  quadrotor_plant#standby: ship\n";
  EXPECT_NE(PlanErrorOf(r).find("unknown component; allowed:"), std::string::npos)
      << PlanErrorOf(r);
}
