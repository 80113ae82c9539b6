// The monitor's aggregation of ComponentStatus (the one liveness implementation that the
// monitor and the launch share), fed directly with statuses and times.
#include <gtest/gtest.h>

#include <sstream>

#include "ShiplandTypes.h"
#include "shipland/monitor/monitor.hpp"

namespace monitor = shipland::monitor;
namespace msg = shipland::msg;

namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

msg::ComponentStatus Status(const std::string& name, int pid, msg::ComponentState state,
                            std::int64_t publish_ns, std::uint64_t received, double cpu_s,
                            const std::string& digest = "00000000000000aa") {
  msg::ComponentStatus s;
  s.component_name(name);
  s.host("air");
  s.pid(pid);
  s.state(state);
  s.publish_system_ns(publish_ns);
  s.cpu_time_s(cpu_s);
  s.scenario_digest(digest);
  msg::InputStatus in;
  in.topic("shipland/quadrotor_state");
  in.heard(received > 0);
  in.received(received);
  in.latency_hist()[31] = 10;  // 10 samples in [1000, 1259) us
  in.latency_max_us(1200.0);
  s.inputs().push_back(in);
  return s;
}

const monitor::ComponentView& View(const monitor::Snapshot& s, const std::string& name) {
  for (const auto& c : s.components) {
    if (c.name == name) return c;
  }
  throw std::runtime_error("no view of " + name);
}

TEST(StatusAggregator, RateCpuAndLatencyOverTheWindow) {
  monitor::StatusAggregator a({"landing_controller"}, 5.0, 2.0);
  for (int i = 0; i <= 4; ++i) {
    a.Add(Status("landing_controller", 7, msg::RUNNING, i * kSecond, 1000 * i, 0.5 * i),
          i * kSecond);
  }
  const monitor::Snapshot s = a.Take(4 * kSecond + kSecond / 2);
  const auto& c = View(s, "landing_controller");
  EXPECT_EQ(c.state, monitor::State::kRunning);
  EXPECT_NEAR(c.status_age_s, 0.5, 1e-9);
  EXPECT_NEAR(c.cpu_percent, 50.0, 1e-9);
  ASSERT_EQ(s.inputs.size(), 1u);
  EXPECT_NEAR(s.inputs[0].rate_hz, 1000.0, 1e-9);
  EXPECT_GE(s.inputs[0].latency_p50_us, 1000.0);
  EXPECT_LT(s.inputs[0].latency_p50_us, 1259.0);
  EXPECT_EQ(s.inputs[0].latency_max_us, 1200.0);
  EXPECT_FALSE(s.any_missing);
  EXPECT_FALSE(s.scenarios_differ);
}

TEST(StatusAggregator, SilentIsMissingUnlessItSaidItStopped) {
  monitor::StatusAggregator a({"vessel_motion", "quadrotor_plant", "recorder"}, 5.0, 2.0);
  a.Add(Status("vessel_motion", 1, msg::RUNNING, 0, 0, 0), 0);
  a.Add(Status("quadrotor_plant", 2, msg::STOPPED, 0, 0, 0), 0);
  monitor::Snapshot s = a.Take(kSecond);
  EXPECT_EQ(View(s, "vessel_motion").state, monitor::State::kRunning);
  EXPECT_EQ(View(s, "recorder").state, monitor::State::kMissing);  // never heard
  EXPECT_LT(View(s, "recorder").status_age_s, 0.0);
  EXPECT_TRUE(s.any_missing);
  s = a.Take(3 * kSecond);
  EXPECT_EQ(View(s, "vessel_motion").state, monitor::State::kMissing);
  EXPECT_EQ(View(s, "quadrotor_plant").state, monitor::State::kStopped);
}

// A status received after the snapshot's `now` was taken (the listener ran in between) is
// heard, age 0: a negative age reads as "never heard" to the launch.
TEST(StatusAggregator, AStatusNewerThanTheSnapshotTimeIsHeard) {
  monitor::StatusAggregator a({"quadrotor_plant"}, 5.0, 2.0);
  a.Add(Status("quadrotor_plant", 2, msg::RUNNING, 0, 0, 0), 2 * kSecond);
  const monitor::Snapshot s = a.Take(2 * kSecond - 1000);
  EXPECT_EQ(View(s, "quadrotor_plant").status_age_s, 0.0);
  EXPECT_EQ(View(s, "quadrotor_plant").state, monitor::State::kRunning);
}

TEST(StatusAggregator, ARestartedComponentStartsAFreshHistory) {
  monitor::StatusAggregator a({"disturbance_observer"}, 5.0, 2.0);
  a.Add(Status("disturbance_observer", 10, msg::RUNNING, 0, 5000, 3.0), 0);
  // Pid 10 silent for more than the 2 s after which it is missing: pid 11 is its restart.
  a.Add(Status("disturbance_observer", 11, msg::RUNNING, 3 * kSecond, 100, 0.1), 3 * kSecond);
  const monitor::Snapshot s = a.Take(3 * kSecond);
  EXPECT_EQ(View(s, "disturbance_observer").pid, 11);
  EXPECT_EQ(s.inputs[0].rate_hz, 0.0);  // one status of the new process: no rate yet
  EXPECT_EQ(View(s, "disturbance_observer").impostor_statuses, 0u);
}

TEST(StatusAggregator, AForgedStatusUnderALiveComponentsNameIsRefusedAndHidesNoFreeze) {
  monitor::StatusAggregator a({"landing_controller"}, 5.0, 2.0);
  a.Add(Status("landing_controller", 10, msg::RUNNING, 0, 5000, 3.0), 0);
  // Pid 10 freezes at t = 0; a forger says RUNNING under its name every second. (Once pid 10
  // has been missing, another pid counts as its restart: the launch, which knows its
  // children's pids, checks those.)
  for (int t = 1; t <= 2; ++t) {
    a.Add(Status("landing_controller", 66, msg::RUNNING, t * kSecond, 5000, 3.0), t * kSecond);
  }
  const monitor::Snapshot s = a.Take(2 * kSecond + kSecond / 2);
  const auto& v = View(s, "landing_controller");
  EXPECT_EQ(v.pid, 10);
  EXPECT_EQ(v.state, monitor::State::kMissing);  // the freeze is seen
  EXPECT_TRUE(s.any_missing);
  EXPECT_EQ(v.impostor_statuses, 2u);  // refused while pid 10 counted as alive (up to 2 s)
  EXPECT_EQ(v.impostor, "pid 66 on host air");
}

TEST(StatusAggregator, DifferentScenariosAreReported) {
  monitor::StatusAggregator a({"vessel_motion", "landing_controller"}, 5.0, 2.0);
  a.Add(Status("vessel_motion", 1, msg::RUNNING, 0, 0, 0, "1111111111111111"), 0);
  a.Add(Status("landing_controller", 2, msg::RUNNING, 0, 0, 0, "2222222222222222"), 0);
  const monitor::Snapshot s = a.Take(kSecond / 2);
  EXPECT_TRUE(s.scenarios_differ);
  EXPECT_NE(monitor::FormatTable(s, 3).find("different scenario files"), std::string::npos);
  EXPECT_TRUE(monitor::ToJson(s)["scenarios_differ"].get<bool>());
}

TEST(StatusAggregator, NewHistogramsAreLeftForTheTakeThatConsumesThem) {
  monitor::StatusAggregator a({"landing_controller"}, 5.0, 2.0);
  a.Add(Status("landing_controller", 7, msg::RUNNING, 0, 10, 0), 0);
  a.Take(kSecond / 4, false);  // liveness only
  const monitor::Snapshot s = a.Take(kSecond / 2, true);
  EXPECT_EQ(s.inputs[0].new_latency_counts[31], 10u);
  EXPECT_EQ(a.Take(kSecond, true).inputs[0].new_latency_counts[31], 0u);
}

}  // namespace

// A consumer that measures no latency (the recorder) shows "-", not a latency of 0 us.
TEST(StatusAggregator, NoLatencyMeasuredShowsADash) {
  monitor::StatusAggregator a({"recorder", "landing_controller"}, 5.0, 2.0);
  msg::ComponentStatus rec = Status("recorder", 8, msg::RUNNING, 0, 1000, 0.1);
  rec.inputs()[0].latency_hist()[31] = 0;
  rec.inputs()[0].latency_max_us(0.0);
  a.Add(rec, 0);
  a.Add(Status("landing_controller", 7, msg::RUNNING, 0, 1000, 0.1), 0);
  const monitor::Snapshot s = a.Take(kSecond / 2);
  ASSERT_EQ(s.inputs.size(), 2u);
  const std::string table = monitor::FormatTable(s, 3);
  std::string recorder_line, controller_line;
  std::istringstream lines(table);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("shipland/quadrotor_state") != 0) continue;
    (line.find(" recorder ") != std::string::npos ? recorder_line : controller_line) = line;
  }
  EXPECT_NE(recorder_line.find(" - "), std::string::npos) << recorder_line;
  EXPECT_EQ(recorder_line.find("0/0/0"), std::string::npos) << recorder_line;
  EXPECT_NE(controller_line.find("/1200"), std::string::npos) << controller_line;
  // The JSON says so too, rather than giving zeros that look measured.
  const nlohmann::json j = monitor::ToJson(s);
  for (const auto& i : j["inputs"]) {
    EXPECT_EQ(i["latency_measured"].get<bool>(), i["consumer"] != "recorder") << i.dump();
  }
}

// The landing as the monitor shows it, from the figures the controller and the plant put in
// their statuses: the phase and the wave-offs, then the touchdown once there is one.
TEST(StatusAggregator, TheMonitorShowsTheLandingPhaseAndTheTouchdown) {
  monitor::StatusAggregator a({}, 5.0, 2.0);
  auto figure = [](msg::ComponentStatus& s, const std::string& name, double value) {
    msg::Figure f;
    f.name(name);
    f.value(value);
    s.figures().push_back(f);
  };
  msg::ComponentStatus controller = Status("landing_controller", 7, msg::RUNNING, 0, 10, 0);
  figure(controller, "landing_phase", 3.0);
  figure(controller, "wave_offs", 1.0);
  a.Add(controller, 0);
  std::string table = monitor::FormatTable(a.Take(0), 3);
  EXPECT_NE(table.find("landing: FINAL, 1 wave-off(s) (landing_controller)"), std::string::npos)
      << table;
  EXPECT_EQ(table.find("touchdown at"), std::string::npos) << table;
  msg::ComponentStatus plant = Status("quadrotor_plant", 8, msg::RUNNING, 0, 10, 0);
  figure(plant, "touchdown_t_s", 32.424);
  figure(plant, "touchdown_sink_mps", 0.31);
  figure(plant, "touchdown_within_limits", 0.0);
  a.Add(plant, 0);
  table = monitor::FormatTable(a.Take(0), 3);
  EXPECT_NE(table.find("touchdown at t = 32.424 s: sink 0.310 m/s, OUTSIDE landing.limits "
                       "(quadrotor_plant)"),
            std::string::npos)
      << table;
}

namespace {

// A status of instance `instance` of component, with one input on topic using instance source.
msg::ComponentStatus WithInput(const std::string& component, int instance, int pid,
                               const std::string& topic, int source, std::uint32_t failovers) {
  msg::ComponentStatus s = Status(component, pid, msg::RUNNING, 0, 100, 0.0);
  s.instance(static_cast<std::uint16_t>(instance));
  s.inputs()[0].topic(topic);
  s.inputs()[0].source_instance(static_cast<std::int16_t>(source));
  s.inputs()[0].failovers(failovers);
  s.inputs()[0].last_failover_seq(failovers > 0 ? 4042 : -1);
  return s;
}

}  // namespace

// A standby reports under its own name (not an impostor of its component); the active instance
// is the one the running consumers use, and it follows them after a failover; a dead
// consumer's last word does not count.
TEST(StatusAggregator, BothInstancesAreShownAndTheActiveIsTheOneTheConsumersUse) {
  monitor::StatusAggregator a({"landing_controller", "landing_controller#standby",
                               "quadrotor_plant", "disturbance_observer"},
                              5.0, 2.0);
  const std::string commands = "shipland/control_command";
  a.Add(WithInput("landing_controller", 0, 10, "shipland/quadrotor_state", 0, 0), 0);
  a.Add(WithInput("landing_controller", 1, 11, "shipland/quadrotor_state", 0, 0), 0);
  a.Add(WithInput("quadrotor_plant", 0, 12, commands, 0, 0), 0);
  a.Add(WithInput("disturbance_observer", 0, 13, commands, 0, 0), 0);
  monitor::Snapshot s = a.Take(kSecond / 2);
  EXPECT_EQ(View(s, "landing_controller").role, "active");
  EXPECT_EQ(View(s, "landing_controller#standby").role, "standby");
  EXPECT_EQ(View(s, "landing_controller#standby").instance, 1);
  EXPECT_EQ(View(s, "landing_controller#standby").pid, 11);
  EXPECT_EQ(View(s, "landing_controller").impostor_statuses, 0u);
  EXPECT_EQ(View(s, "quadrotor_plant").role, "");  // it runs no standby
  // The consumers changed over.
  a.Add(WithInput("quadrotor_plant", 0, 12, commands, 1, 1), kSecond);
  a.Add(WithInput("disturbance_observer", 0, 13, commands, 1, 1), kSecond);
  s = a.Take(kSecond + kSecond / 2);
  EXPECT_EQ(View(s, "landing_controller").role, "standby");
  EXPECT_EQ(View(s, "landing_controller#standby").role, "active");
  const std::string table = monitor::FormatTable(s, 7);
  EXPECT_NE(table.find("landing_controller#standby (active)"), std::string::npos) << table;
  EXPECT_NE(table.find("~ quadrotor_plant uses instance 1 of shipland/control_command after 1 "
                       "failover(s), the latest from step 4042"),
            std::string::npos)
      << table;
  const auto j = monitor::ToJson(s);
  bool seen = false;
  for (const auto& c : j["components"]) {
    if (c["name"] == "landing_controller#standby")
      seen = c["role"] == "active" && c["instance"] == 1;
  }
  EXPECT_TRUE(seen) << j.dump();
  // Only the observer still runs (the plant's status is 3 s old: missing); it went back to 0.
  a.Add(WithInput("disturbance_observer", 0, 13, commands, 0, 2), 4 * kSecond);
  s = a.Take(4 * kSecond);
  EXPECT_EQ(View(s, "landing_controller").role, "active");
}
