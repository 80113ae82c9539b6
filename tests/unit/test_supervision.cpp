// The launch's pure pieces: when the faults of a schedule act (FaultClock) and what the
// components' statuses say of them (LivenessJudge), on constructed schedules and snapshots.
#include <gtest/gtest.h>

#include "shipland/launch/fault_clock.hpp"
#include "shipland/launch/liveness.hpp"

namespace config = shipland::config;
namespace launch = shipland::launch;
namespace monitor = shipland::monitor;
using K = config::FaultSpec::Kind;
using F = launch::Finding::Kind;

namespace {

config::FaultSpec Fault(K kind, const std::string& target, double at_s, double duration_s) {
  config::FaultSpec f;
  f.kind = kind;
  f.target = target;
  f.topic = kind == K::kDrop ? "shipland/vessel_state" : "";
  f.at_s = at_s;
  f.duration_s = duration_s;
  return f;
}

std::vector<std::pair<std::size_t, bool>> Steps(launch::FaultClock& c, double t) {
  std::vector<std::pair<std::size_t, bool>> out;
  for (const auto& d : c.Advance(t)) out.emplace_back(d.index, d.begins);
  return out;
}

monitor::ComponentView View(const std::string& name, monitor::State state, double age_s,
                            int pid = 100, const std::string& host = "air") {
  monitor::ComponentView v;
  v.name = name;
  v.state = state;
  v.status_age_s = age_s;
  v.pid = pid;
  v.host = host;
  return v;
}

}  // namespace

TEST(FaultClock, EachFaultBeginsAndEndsOnceInScheduleOrderAndAKillNeverEnds) {
  launch::FaultClock clock(
      {Fault(K::kFreeze, "vessel_motion", 1.0, 2.0), Fault(K::kDrop, "", 1.5, 0.5),
       Fault(K::kKill, "landing_controller", 2.0, 0)},
      [](const config::FaultSpec&) { return true; });
  using V = std::vector<std::pair<std::size_t, bool>>;
  EXPECT_EQ(Steps(clock, -1.0), V{}) << "before the run's time is known";
  EXPECT_EQ(Steps(clock, 0.99), V{});
  EXPECT_EQ(Steps(clock, 1.0), (V{{0, true}}));
  EXPECT_EQ(Steps(clock, 1.0), V{}) << "once";
  EXPECT_EQ(Steps(clock, 2.0), (V{{1, true}, {1, false}, {2, true}}));
  EXPECT_EQ(Steps(clock, 2.99), V{});
  EXPECT_EQ(Steps(clock, 3.0), (V{{0, false}}));
  EXPECT_EQ(Steps(clock, 100.0), V{}) << "a kill has no end";
}

TEST(FaultClock, AFreezeOfAnotherHostsComponentIsThatHostsToApply) {
  launch::FaultClock clock({Fault(K::kFreeze, "vessel_motion", 1.0, 1.0),
                            Fault(K::kFreeze, "quadrotor_plant", 1.0, 1.0)},
                           [](const config::FaultSpec& f) { return f.target != "vessel_motion"; });
  using V = std::vector<std::pair<std::size_t, bool>>;
  EXPECT_EQ(Steps(clock, 5.0), (V{{1, true}, {1, false}}));
}

TEST(Liveness, LocalComponentsNeverStartedSilentExcusedHeardAgainAndImpersonated) {
  launch::LivenessJudge judge({15.0, 3.0, 30.0, {"air"}});
  const std::vector<launch::LivenessJudge::Local> children = {{"quadrotor_plant", 100, false},
                                                              {"landing_controller", 101, false}};
  monitor::Snapshot s;
  s.components = {View("quadrotor_plant", monitor::State::kRunning, 0.1),
                  View("landing_controller", monitor::State::kMissing, -1.0, 101)};
  // Never heard: nothing before the startup time, then never started.
  EXPECT_TRUE(judge.JudgeLocal(s, children, 10.0, true).empty());
  auto f = judge.JudgeLocal(s, children, 16.0, true);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, F::kNeverStarted);
  EXPECT_EQ(f[0].component, "landing_controller");
  // Heard, then silent: found once; not while excused (frozen by the schedule) or while the
  // launch catches up after its own stall.
  s.components[1] = View("landing_controller", monitor::State::kMissing, 2.5, 101);
  EXPECT_TRUE(judge.JudgeLocal(s, {{"landing_controller", 101, true}}, 20.0, true).empty());
  EXPECT_TRUE(judge.JudgeLocal(s, children, 20.0, false).empty());
  f = judge.JudgeLocal(s, children, 20.0, true);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, F::kSilent);
  EXPECT_DOUBLE_EQ(f[0].age_s, 2.5);
  EXPECT_TRUE(judge.JudgeLocal(s, children, 21.0, true).empty()) << "said once";
  s.components[1] = View("landing_controller", monitor::State::kRunning, 0.1, 101);
  f = judge.JudgeLocal(s, children, 22.0, true);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, F::kHeardAgain);
  // A status under the plant's name from another process of this host.
  s.components[0] = View("quadrotor_plant", monitor::State::kRunning, 0.1, 999, "air");
  f = judge.JudgeLocal(s, children, 23.0, true);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, F::kImpersonated);
  EXPECT_EQ(f[0].pid, 999);
  // ... but one on another host is not this host's child.
  s.components[0] = View("quadrotor_plant", monitor::State::kRunning, 0.1, 999, "ship");
  launch::LivenessJudge fresh({15.0, 3.0, 30.0, {"air"}});
  EXPECT_TRUE(fresh.JudgeLocal(s, children, 23.0, true).empty());
}

// A restarted process (standby.restart): the dead one's statuses, under its name and pid, are
// neither an impostor nor its silence until its own come; another pid still is an impostor.
TEST(Liveness, ARestartedProcessIsNotTakenForAnImpostorOfItsDeadOne) {
  launch::LivenessJudge judge({15.0, 3.0, 30.0, {"air"}});
  monitor::Snapshot s;
  s.components = {View("landing_controller", monitor::State::kMissing, 4.0, 101, "air")};
  EXPECT_TRUE(judge.JudgeLocal(s, {{"landing_controller", 202, true, 101}}, 20.0, true).empty());
  s.components[0] = View("landing_controller", monitor::State::kRunning, 0.1, 202, "air");
  EXPECT_TRUE(judge.JudgeLocal(s, {{"landing_controller", 202, false, 101}}, 21.0, true).empty());
  s.components[0] = View("landing_controller", monitor::State::kRunning, 0.1, 303, "air");
  const auto f = judge.JudgeLocal(s, {{"landing_controller", 202, false, 101}}, 22.0, true);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, F::kImpersonated);
}

TEST(Liveness, AnotherHostsComponentIsDiscoveredQuietThenLostAndHeardAgain) {
  launch::LivenessJudge judge({15.0, 3.0, 30.0, {"air"}});
  const std::vector<std::string> remote = {"vessel_motion"};
  monitor::Snapshot s;
  s.components = {View("vessel_motion", monitor::State::kMissing, -1.0, 7, "ship")};
  EXPECT_TRUE(judge.JudgeRemote(s, remote, 29.0, true).empty());
  auto f = judge.JudgeRemote(s, remote, 31.0, true);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, F::kNotDiscovered);
  s.components[0] = View("vessel_motion", monitor::State::kRunning, 0.2, 7, "ship");
  f = judge.JudgeRemote(s, remote, 32.0, true);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, F::kDiscovered);
  // Quiet beyond the status timeout: a warning once; beyond the peer timeout: lost.
  s.components[0] = View("vessel_motion", monitor::State::kMissing, 4.0, 7, "ship");
  EXPECT_TRUE(judge.JudgeRemote(s, remote, 33.0, false).empty()) << "catching up";
  f = judge.JudgeRemote(s, remote, 33.0, true);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, F::kRemoteQuiet);
  s.components[0].status_age_s = 31.0;
  f = judge.JudgeRemote(s, remote, 60.0, true);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, F::kRemoteLost);
  s.components[0] = View("vessel_motion", monitor::State::kRunning, 0.5, 7, "ship");
  f = judge.JudgeRemote(s, remote, 61.0, true);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, F::kHeardAgain);
  // A stopped component is not quiet.
  s.components[0] = View("vessel_motion", monitor::State::kStopped, 100.0, 7, "ship");
  EXPECT_TRUE(judge.JudgeRemote(s, remote, 200.0, true).empty());
}
