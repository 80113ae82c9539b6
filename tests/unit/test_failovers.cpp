// The fault report's failovers on constructed timelines: each reader's switch is grouped with
// the others of its component, instance and cause; a reader that changed over early because its
// instance was late under load is reported as such, and the kill's failover is still there,
// with every reader's switch, step and cause.
#include <gtest/gtest.h>

#include "shipland/recording/failovers.hpp"

namespace recording = shipland::recording;

namespace {

constexpr double kDt = 0.001;

recording::ReaderSwitch Switch(const std::string& consumer, const std::string& topic,
                               std::int64_t first, std::int64_t last) {
  return {consumer, topic, "landing_controller", 0, 1, first, last};
}

}  // namespace

TEST(Failovers, AnEarlyLateSwitchOfOneReaderIsItsOwnEventAndTheKillsFailoverKeepsItsReaders) {
  // The controller killed at step 4000 (fault 0); the observer's reader of ControlCommand had
  // switched at step 3477, 523 steps before, because one command came a deadline late.
  const std::vector<recording::InstanceFault> faults = {{0, "kill", "landing_controller", 0, 4000}};
  const auto events = recording::GroupFailovers(
      {Switch("quadrotor_plant", "shipland/control_command", 4030, 3999),
       Switch("disturbance_observer", "shipland/control_command", 3477, 3476),
       Switch("monitor", "shipland/landing_status", 4041, 3999)},
      faults, kDt);
  ASSERT_EQ(events.size(), 2u) << events.dump(2);
  const auto& late = events[0];
  EXPECT_EQ(late["switched_at_step"], 3477);
  EXPECT_EQ(late["cause"], "late: its instance sent nothing valid for the failover time");
  EXPECT_TRUE(late["fault_index"].is_null());
  ASSERT_EQ(late["readers"].size(), 1u);
  EXPECT_EQ(late["readers"][0]["consumer"], "disturbance_observer");

  const auto& kill = events[1];
  EXPECT_EQ(kill["cause"], "kill of fault 0 at 4.000 s");
  EXPECT_EQ(kill["fault_index"], 0);
  EXPECT_EQ(kill["from"], "landing_controller");
  EXPECT_EQ(kill["to"], "landing_controller#standby");
  EXPECT_EQ(kill["switched_at_step"], 4030);
  EXPECT_EQ(kill["last_reader_switched_at_step"], 4041);
  EXPECT_EQ(kill["steps_without_valid_sample"], 41);  // 4000 .. 4040 for the monitor's reader
  ASSERT_EQ(kill["readers"].size(), 2u);
  EXPECT_EQ(kill["readers"][0]["consumer"], "quadrotor_plant");
  EXPECT_EQ(kill["readers"][0]["last_step_of_from"], 3999);
  EXPECT_EQ(kill["readers"][1]["topic"], "shipland/landing_status");
}

TEST(Failovers, SwitchesMoreThanASecondApartOrToAnotherInstanceAreSeparateEvents) {
  const std::vector<recording::InstanceFault> faults = {
      {0, "freeze", "landing_controller", 0, 1000}, {1, "kill", "landing_controller", 1, 5000}};
  auto back = Switch("quadrotor_plant", "shipland/control_command", 5020, 4999);
  back.from = 1;
  back.to = 0;
  const auto events = recording::GroupFailovers(
      {Switch("quadrotor_plant", "shipland/control_command", 1020, 999), back,
       Switch("disturbance_observer", "shipland/control_command", 2100, 2099)},
      faults, kDt);
  ASSERT_EQ(events.size(), 3u) << events.dump(2);
  EXPECT_EQ(events[0]["cause"], "freeze of fault 0 at 1.000 s");
  // 1.08 s after the freeze: beyond the second in which a switch is the fault's.
  EXPECT_EQ(events[1]["cause"], "late: its instance sent nothing valid for the failover time");
  EXPECT_EQ(events[2]["cause"], "kill of fault 1 at 5.000 s");
  EXPECT_EQ(events[2]["to"], "landing_controller");
}
