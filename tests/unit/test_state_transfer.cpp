// The state transfer of a rejoining process (components/state_transfer.hpp) over the loopback
// bus: an instance offers its role's state every period of steps, a rejoining one takes the
// newest it may and restores its role from it; a state of its own instance, another build or
// scenario, beyond the horizon or whose bytes do not match its digest is refused, as is one of
// a second writer of an instance while its first offers; and a rejoin that finds no state it
// can take gives up after standby.rejoin_timeout_s.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "ShiplandTypes.h"
#include "shipland/components/state_transfer.hpp"
#include "shipland/config/scenario_config.hpp"
#include "shipland/core/state_io.hpp"
#include "shipland/dds/loopback.hpp"
#include "shipland/dds/topics.hpp"

namespace components = shipland::components;
namespace core = shipland::core;
namespace msg = shipland::msg;
namespace sdds = shipland::dds;
namespace sim = shipland::sim;

namespace {

sim::Scenario Paper() {
  auto c =
      shipland::config::LoadScenarioFile(std::string(SHIPLAND_SOURCE_DIR) + "/configs/paper.yaml");
  c.scenario.sim.horizon_s = 2.0;
  return c.scenario;
}

// vessel_motion runs a standby and restarts; a rejoin gives up after 0.2 s.
sim::StandbySettings Standby() {
  sim::StandbySettings s;
  s.components = {"vessel_motion"};
  s.restart = {"vessel_motion"};
  s.rejoin_timeout_s = 0.2;
  return s;
}

std::vector<std::uint8_t> Bytes(const sim::VesselSample& v) {
  std::vector<std::uint8_t> out(sizeof(v.state) + sizeof(v.deck));
  std::memcpy(out.data(), &v.state, sizeof(v.state));
  std::memcpy(out.data() + sizeof(v.state), &v.deck, sizeof(v.deck));
  return out;
}

TEST(StateTransfer, TheRejoinerTakesTheNewestStateItMayAndGoesOnFromIt) {
  const sim::Scenario s = Paper();
  sdds::LoopbackBus bus;
  sdds::Transport active_t(bus), rejoin_t(bus);
  active_t.set_instance(1);
  components::StateTransfer offer(active_t, "vessel_motion", 1, "d1", s, Standby(), true, true,
                                  false);
  components::StateTransfer rejoin(rejoin_t, "vessel_motion", 0, "d1", s, Standby(), true, true,
                                   true);
  sim::VesselMotionRole active(s), fresh(s);
  offer.Bind(active);
  rejoin.Bind(fresh);
  sim::StepSamples none, out;
  for (std::int64_t k = 0; k <= 550; ++k) {
    active.Step(k, none, out);
    offer.Offer(k);  // every 100 steps: 0, 100, ..., 500
  }
  ASSERT_TRUE(rejoin.rejoining());
  const auto step =
      rejoin.Rejoin([](std::int64_t n) { return n >= 400 ? "" : "old"; }, [] { return false; });
  ASSERT_TRUE(step.has_value());
  EXPECT_EQ(*step, 500);
  EXPECT_FALSE(rejoin.rejoining());
  // The rejoined role goes on from step 501 as the active one does from 551 on its own steps:
  // the vessel's step 501 from the restored state equals a run that went through.
  sim::VesselMotionRole through(s);
  sim::StepSamples a, b;
  for (std::int64_t k = 0; k <= 501; ++k) through.Step(k, none, a);
  fresh.Step(501, none, b);
  EXPECT_EQ(Bytes(*a.vessel), Bytes(*b.vessel));
  const auto hot = rejoin.Hot(501);
  ASSERT_TRUE(hot.has_value());
  EXPECT_EQ(hot->first, 1);
  EXPECT_FALSE(rejoin.Hot(502).has_value());  // once
}

msg::RoleState StateOf(const sim::Scenario& s, int instance, std::uint64_t seq) {
  sim::VesselMotionRole role(s);
  core::StateWriter w;
  role.Save(w);
  msg::RoleState m;
  m.component_name("vessel_motion");
  m.instance(static_cast<std::uint16_t>(instance));
  m.version(components::BuildVersion());
  m.scenario_digest("d1");
  m.seq(seq);
  m.state(w.bytes());
  m.digest(components::StateDigest(m.state()));
  return m;
}

TEST(StateTransfer, AStateItMustNotTakeIsRefusedNamingTheField) {
  const sim::Scenario s = Paper();
  auto check = [&](const msg::RoleState& m) {
    return components::CheckRoleState(m, "vessel_motion", 0, "d1", s.ControlSteps());
  };
  EXPECT_EQ(check(StateOf(s, 1, 100)), "");
  EXPECT_NE(check(StateOf(s, 0, 100)).find("instance = 0 (its own)"), std::string::npos);
  EXPECT_NE(check(StateOf(s, 2, 100)).find("instance = 2"), std::string::npos);
  auto m = StateOf(s, 1, 100);
  m.version("0.0.1");
  EXPECT_NE(check(m).find("version = 0.0.1"), std::string::npos) << check(m);
  m = StateOf(s, 1, 100);
  m.scenario_digest("other");
  EXPECT_NE(check(m).find("scenario_digest = other"), std::string::npos);
  m = StateOf(s, 1, 100000);
  EXPECT_NE(check(m).find("the horizon ends at step 2000"), std::string::npos) << check(m);
  m = StateOf(s, 1, 100);
  m.state()[3] ^= 0x40;  // corrupted on the way
  EXPECT_NE(check(m).find("digest = "), std::string::npos) << check(m);
  // Another component's state is not this process's business (no refusal).
  m = StateOf(s, 1, 100);
  m.component_name("landing_controller");
  EXPECT_EQ(check(m), "");
}

TEST(StateTransfer, ARejoinWithOnlyRefusedStatesGivesUpAfterItsTimeout) {
  const sim::Scenario s = Paper();
  sdds::LoopbackBus bus;
  sdds::Transport forger_t(bus), rejoin_t(bus);
  components::StateTransfer rejoin(rejoin_t, "vessel_motion", 0, "d1", s, Standby(), true, true,
                                   true);
  sim::VesselMotionRole fresh(s);
  rejoin.Bind(fresh);
  auto forger = forger_t.MakeWriter<msg::RoleStatePubSubType>(
      sdds::topics::kRoleState, sdds::topics::kRoleStateWriterProfile);
  msg::RoleState m = StateOf(s, 1, 100);
  m.digest(m.digest() + 1);
  forger->Publish(m);
  EXPECT_FALSE(rejoin.Rejoin([](std::int64_t) { return ""; }, [] { return false; }));
  EXPECT_TRUE(rejoin.rejoining());
}

TEST(StateTransfer, ASecondWriterOfAnInstanceIsRefusedWhileItsOwnerOffers) {
  const sim::Scenario s = Paper();
  sdds::LoopbackBus bus;
  sdds::Transport active_t(bus), forger_t(bus), rejoin_t(bus);
  active_t.set_instance(1);
  components::StateTransfer offer(active_t, "vessel_motion", 1, "d1", s, Standby(), true, true,
                                  false);
  components::StateTransfer rejoin(rejoin_t, "vessel_motion", 0, "d1", s, Standby(), true, true,
                                   true);
  sim::VesselMotionRole active(s), fresh(s);
  offer.Bind(active);
  rejoin.Bind(fresh);
  auto forger = forger_t.MakeWriter<msg::RoleStatePubSubType>(
      sdds::topics::kRoleState, sdds::topics::kRoleStateWriterProfile);
  sim::StepSamples none, out;
  for (std::int64_t k = 0; k <= 550; ++k) {
    active.Step(k, none, out);
    offer.Offer(k);
    if (k == 50) {
      msg::RoleState m = StateOf(s, 1, 1900);  // well formed, its digest right, far ahead
      forger->Publish(m);
    }
  }
  const auto step =
      rejoin.Rejoin([](std::int64_t n) { return n >= 400 ? "" : "old"; }, [] { return false; });
  ASSERT_TRUE(step.has_value());
  EXPECT_EQ(*step, 500);  // the owner's newest, not the forger's
}

TEST(StateTransfer, OnceTheOwnerIsGoneAnotherWriterOffersTheInstancesStates) {
  const sim::Scenario s = Paper();
  sdds::LoopbackBus bus;
  sdds::Transport first_t(bus), second_t(bus), rejoin_t(bus);
  first_t.set_instance(1);
  second_t.set_instance(1);
  components::StateTransfer rejoin(rejoin_t, "vessel_motion", 0, "d1", s, Standby(), true, true,
                                   true);
  sim::VesselMotionRole fresh(s);
  rejoin.Bind(fresh);
  sim::StepSamples none, out;
  {
    components::StateTransfer first(first_t, "vessel_motion", 1, "d1", s, Standby(), true, true,
                                    false);
    sim::VesselMotionRole role(s);
    first.Bind(role);
    for (std::int64_t k = 0; k <= 100; ++k) {
      role.Step(k, none, out);
      first.Offer(k);
    }
  }  // its writer unmatched (a process that died and whose lease ended)
  components::StateTransfer second(second_t, "vessel_motion", 1, "d1", s, Standby(), true, true,
                                   false);
  sim::VesselMotionRole role(s);
  second.Bind(role);
  for (std::int64_t k = 0; k <= 300; ++k) {
    role.Step(k, none, out);
    if (k >= 200) second.Offer(k);
  }
  const auto step =
      rejoin.Rejoin([](std::int64_t n) { return n >= 200 ? "" : "old"; }, [] { return false; });
  ASSERT_TRUE(step.has_value());
  EXPECT_EQ(*step, 300);
}

// An owner that offers nothing for kOwnerSilentS (a writer stalled, its participant not yet
// gone) gives the instance up: another writer's states are taken, and the silent one's newest,
// far ahead, no longer holds the rejoin back.
TEST(StateTransfer, AnOwnerSilentForItsBoundGivesTheInstanceToAnotherWriter) {
  const sim::Scenario s = Paper();
  sdds::LoopbackBus bus;
  sdds::Transport stalled_t(bus), second_t(bus), rejoin_t(bus);
  second_t.set_instance(1);
  components::StateTransfer rejoin(rejoin_t, "vessel_motion", 0, "d1", s, Standby(), true, true,
                                   true);
  sim::VesselMotionRole fresh(s);
  rejoin.Bind(fresh);
  auto stalled = stalled_t.MakeWriter<msg::RoleStatePubSubType>(
      sdds::topics::kRoleState, sdds::topics::kRoleStateWriterProfile);
  msg::RoleState far = StateOf(s, 1, 1900);
  stalled->Publish(far);  // owns instance 1, then says nothing
  std::this_thread::sleep_for(
      std::chrono::duration<double>(components::StateTransfer::kOwnerSilentS + 0.1));
  components::StateTransfer second(second_t, "vessel_motion", 1, "d1", s, Standby(), true, true,
                                   false);
  sim::VesselMotionRole role(s);
  second.Bind(role);
  sim::StepSamples none, out;
  for (std::int64_t k = 0; k <= 300; ++k) {
    role.Step(k, none, out);
    second.Offer(k);
  }
  const auto step = rejoin.Rejoin(
      [](std::int64_t n) { return n >= 200 && n <= 1000 ? "" : "not a step this run can use"; },
      [] { return false; });
  ASSERT_TRUE(step.has_value());
  EXPECT_EQ(*step, 300);
}

}  // namespace
