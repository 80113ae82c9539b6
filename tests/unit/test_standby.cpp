// The readers' side of a standby (dds/step_gate.hpp, its rule dds/standby_rule.hpp;
// docs/standby.md): which instance's samples a reader delivers, when it changes over, what it
// delivers then, and what it refuses; with the clock injected. Links the DDS glue and the
// scenario reader alone.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "failsafe_fixture.hpp"
#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/dds/loopback.hpp"
#include "shipland/dds/topics.hpp"
#include "shipland/dds/validation.hpp"

namespace {

using namespace shipland;
using namespace shipland::testing;
namespace sdds = shipland::dds;
using Rx = sdds::Received<msg::ControlCommand>;

constexpr std::int64_t kMs = 1'000'000;

// A command of step k from instance i (writer GUID byte 15 = w), arrived at t_ms.
Rx Command(std::uint64_t k, int i, double t_ms, std::uint8_t w = 0) {
  msg::ControlCommand m;
  m.U()[0] = 5.0;  // within the saturation bounds
  sdds::StampNow(m.stamp(), k, static_cast<double>(k) * S().sim.control_dt_s);
  m.stamp().instance(static_cast<std::uint16_t>(i));
  Rx r;
  r.sample = m;
  r.receive_steady_ns = static_cast<std::int64_t>(t_ms * 1e6);
  r.writer[15] = w != 0 ? w : static_cast<std::uint8_t>(i + 1);
  return r;
}

sdds::StandbyRule TwoInstances() {
  sdds::StandbyRule r;
  r.instances = 2;
  r.failover_ns = 10 * kMs;
  r.grace_ns = 200 * kMs;
  return r;
}

// A gate and what its reader delivers (Route, as both transports call it).
struct Reader {
  sdds::StepGate<msg::ControlCommand> gate{"ControlCommand", sdds::ValidationLimits::Of(S()),
                                           sdds::StepRule::kLockstep, true, TwoInstances()};
  sdds::ReaderCounters counters;
  std::vector<Rx> delivered;
  std::optional<sdds::Refusal> Offer(const Rx& r) {
    std::string field;
    if (const auto why = gate.Check(r, &field)) {
      counters.Refused(*why, field);
      return why;
    }
    sdds::Route<msg::ControlCommand>(&gate, counters, r,
                                     [this](const Rx& x) { delivered.push_back(x); });
    return std::nullopt;
  }
  void Poll(double t_ms) {
    sdds::TakeOverIfDue(gate, counters, static_cast<std::int64_t>(t_ms * 1e6),
                        [this](const Rx& x) { delivered.push_back(x); });
  }
  std::vector<std::pair<std::uint64_t, int>> Steps() const {
    std::vector<std::pair<std::uint64_t, int>> out;
    for (const auto& r : delivered)
      out.emplace_back(r.sample.stamp().seq(), r.sample.stamp().instance());
    return out;
  }
};

using Steps = std::vector<std::pair<std::uint64_t, int>>;

TEST(Standby, TheFirstInstanceIsUsedAndTheStandbysSamplesAreKeptNotDelivered) {
  Reader r;
  for (std::uint64_t k = 0; k < 5; ++k) {
    EXPECT_FALSE(r.Offer(Command(k, 1, static_cast<double>(k))));  // the standby first
    EXPECT_FALSE(r.Offer(Command(k, 0, static_cast<double>(k) + 0.2)));
  }
  r.Poll(5.0);
  EXPECT_EQ(r.Steps(), (Steps{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}}));
  EXPECT_EQ(r.counters.source_instance.load(), 0);
  EXPECT_EQ(r.counters.failovers.load(), 0u);
}

TEST(Standby, AfterOneSilentDeadlineTheStandbysNextStepsAreDeliveredAndNoStepTwice) {
  Reader r;
  for (std::uint64_t k = 0; k <= 4; ++k) r.Offer(Command(k, 0, static_cast<double>(k)));
  // The standby is two steps ahead when the first falls silent after step 4.
  for (std::uint64_t k = 0; k <= 6; ++k) r.Offer(Command(k, 1, static_cast<double>(k)));
  r.Poll(14.9);  // the standby's step 5 has waited 9.9 ms for the first's: not yet
  EXPECT_EQ(r.delivered.size(), 5u);
  r.Poll(15.1);  // one deadline (10 ms)
  EXPECT_EQ(r.Steps(), (Steps{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}, {5, 1}, {6, 1}}));
  EXPECT_EQ(r.counters.failovers.load(), 1u);
  EXPECT_EQ(r.counters.last_failover_seq.load(), 5);
  EXPECT_EQ(r.counters.last_failover_from_seq.load(), 4);
  EXPECT_EQ(r.counters.source_instance.load(), 1);
  // From now on the standby's new samples are delivered as they come.
  r.Offer(Command(7, 1, 15.0));
  EXPECT_EQ(r.Steps().back(), (std::pair<std::uint64_t, int>{7, 1}));
}

TEST(Standby, AFormerInstanceThatComesBackDoesNotTakeBackOver) {
  Reader r;
  r.Offer(Command(0, 0, 0.0));
  r.Offer(Command(0, 1, 0.1));
  r.Offer(Command(1, 1, 1.0));
  r.Offer(Command(2, 1, 11.5));  // its step 1 waited 10.5 ms: the standby's 1 and 2 delivered
  EXPECT_EQ(r.Steps(), (Steps{{0, 0}, {1, 1}, {2, 1}}));
  // The first thaws with its steps 1 .. 4 (a frozen process catching up): none is used, and
  // while the standby keeps sending nothing changes back.
  for (std::uint64_t k = 1; k <= 4; ++k) EXPECT_FALSE(r.Offer(Command(k, 0, 12.0)));
  r.Offer(Command(3, 1, 12.5));
  r.Offer(Command(4, 1, 13.0));
  r.Poll(20.0);
  EXPECT_EQ(r.Steps(), (Steps{{0, 0}, {1, 1}, {2, 1}, {3, 1}, {4, 1}}));
  EXPECT_EQ(r.counters.failovers.load(), 1u);
  // Only once the standby (now in use) falls silent does the reader go back to the first.
  r.Offer(Command(5, 0, 14.0));
  r.Offer(Command(6, 0, 24.5));
  EXPECT_EQ(r.Steps().back(), (std::pair<std::uint64_t, int>{6, 0}));
  EXPECT_EQ(r.counters.failovers.load(), 2u);
}

TEST(Standby, RefusedSamplesOfTheInstanceInUseCountAsSilence) {
  Reader r;
  r.Offer(Command(0, 0, 0.0));
  r.Offer(Command(0, 1, 0.0));
  for (std::uint64_t k = 1; k <= 12; ++k) {
    Rx bad = Command(k, 0, static_cast<double>(k));
    bad.sample.U0()[0] = std::nan("");  // corrupt: refused for what it holds
    EXPECT_EQ(r.Offer(bad), sdds::Refusal::kNotFinite);
    r.Offer(Command(k, 1, static_cast<double>(k) + 0.1));
  }
  // 11.1 ms after its last valid sample the standby's steps from 1 on are used.
  ASSERT_GE(r.delivered.size(), 2u);
  EXPECT_EQ(r.Steps()[1], (std::pair<std::uint64_t, int>{1, 1}));
  EXPECT_EQ(r.Steps().back(), (std::pair<std::uint64_t, int>{12, 1}));
  EXPECT_EQ(r.counters.failovers.load(), 1u);
}

TEST(Standby, AFirstInstanceLateByLessThanTheDeadlineOnEveryStepIsKept) {
  Reader r;
  for (std::uint64_t k = 0; k < 100; ++k) {
    r.Offer(Command(k, 1, static_cast<double>(k)));
    r.Offer(Command(k, 0, static_cast<double>(k) + 9.5));  // 9.5 ms behind, every step
  }
  r.Poll(109.0);
  EXPECT_EQ(r.delivered.size(), 100u);
  EXPECT_EQ(r.counters.failovers.load(), 0u);
  EXPECT_EQ(r.counters.source_instance.load(), 0);
}

TEST(Standby, ALateJoinerServedTheStandbysHistoryFirstStaysOnTheFirst) {
  // TRANSIENT_LOCAL: each writer's history comes in a burst of its own, the standby's 20 ms
  // before the first's.
  Reader r;
  for (std::uint64_t k = 0; k < 50; ++k) r.Offer(Command(k, 1, 0.01 * static_cast<double>(k)));
  for (std::uint64_t k = 0; k < 50; ++k)
    r.Offer(Command(k, 0, 20.0 + 0.01 * static_cast<double>(k)));
  r.Poll(21.0);
  EXPECT_EQ(r.delivered.size(), 50u);
  EXPECT_EQ(r.counters.failovers.load(), 0u);
  EXPECT_EQ(r.counters.source_instance.load(), 0);
}

TEST(Standby, AStallOfBothIsNoReasonToChangeOver) {
  // Both wait 50 ms for an input of theirs (the failover upstream, a stalled machine), then
  // the standby comes back 1 ms before the first: its steps waited 1 ms, not 51.
  Reader r;
  r.Offer(Command(0, 0, 0.0));
  r.Offer(Command(0, 1, 0.0));
  r.Offer(Command(1, 1, 50.0));
  r.Offer(Command(1, 0, 51.0));
  r.Offer(Command(2, 1, 51.5));
  r.Offer(Command(2, 0, 52.0));
  r.Poll(55.0);
  EXPECT_EQ(r.Steps(), (Steps{{0, 0}, {1, 0}, {2, 0}}));
  EXPECT_EQ(r.counters.failovers.load(), 0u);
}

TEST(Standby, AFirstInstanceNeverHeardIsWaitedForTheStartupGrace) {
  Reader r;
  for (int t = 0; t <= 150; t += 5) r.Offer(Command(static_cast<std::uint64_t>(t / 5), 1, t));
  EXPECT_TRUE(r.delivered.empty());  // 150 ms: within the 200 ms grace
  for (int t = 155; t <= 205; t += 5) r.Offer(Command(static_cast<std::uint64_t>(t / 5), 1, t));
  ASSERT_FALSE(r.delivered.empty());
  EXPECT_EQ(r.Steps().front(), (std::pair<std::uint64_t, int>{0, 1}));
  EXPECT_EQ(r.counters.last_failover_from_seq.load(), -1);
}

TEST(Standby, ASecondWriterClaimingAnInstanceIsRefusedAsForeign) {
  Reader r;
  r.Offer(Command(0, 0, 0.0));
  r.Offer(Command(0, 1, 0.0));
  std::string field;
  EXPECT_EQ(r.gate.Check(Command(1, 1, 1.0, /*w=*/9), &field), sdds::Refusal::kForeignWriter);
  EXPECT_NE(field.find("locked onto"), std::string::npos) << field;
  EXPECT_EQ(r.gate.Check(Command(1, 2, 1.0, /*w=*/9), &field), sdds::Refusal::kForeignWriter);
  EXPECT_NE(field.find("stamp.instance = 2"), std::string::npos) << field;
}

// A restarted process rejoins with a new writer: it takes the instance of a writer silent for
// longer than the failover time, as the standby, from its own first step (a lockstep rejoiner
// starts behind); a live instance's lock is never taken.
TEST(Standby, ANewWriterTakesASilentInstanceAsTheStandbyAndNeverALiveOne) {
  Reader r;
  for (std::uint64_t k = 0; k < 10; ++k) {
    r.Offer(Command(k, 0, static_cast<double>(k)));
    r.Offer(Command(k, 1, static_cast<double>(k) + 0.3));
  }
  // Instance 0 dies after step 9; instance 1 takes over 10 ms later.
  for (std::uint64_t k = 10; k < 40; ++k) r.Offer(Command(k, 1, static_cast<double>(k)));
  r.Poll(40.0);
  ASSERT_EQ(r.counters.source_instance.load(), 1);
  const std::size_t before = r.delivered.size();
  // Its restart: a new writer claiming instance 0, from step 30 (behind: not delivered, no
  // refusal), then on with the steps.
  for (std::uint64_t k = 30; k < 45; ++k) {
    EXPECT_FALSE(r.Offer(Command(k, 0, 40.0 + static_cast<double>(k - 30) * 0.1, /*w=*/7)))
        << "step " << k;
  }
  for (std::uint64_t k = 40; k < 45; ++k)
    r.Offer(Command(k, 1, 41.0 + static_cast<double>(k - 40)));
  for (std::size_t i = before; i < r.delivered.size(); ++i) {
    EXPECT_EQ(r.delivered[i].sample.stamp().instance(), 1)
        << "step " << r.delivered[i].sample.stamp().seq();
  }
  // A third writer on instance 0 while the rejoined one is live: foreign.
  std::string field;
  EXPECT_EQ(r.gate.Check(Command(45, 0, 45.5, /*w=*/9), &field), sdds::Refusal::kForeignWriter);
  // Nor on the live instance 1.
  EXPECT_EQ(r.gate.Check(Command(45, 1, 45.5, /*w=*/9), &field), sdds::Refusal::kForeignWriter);
  // The rejoined instance is the standby: when instance 1 dies it takes over.
  for (std::uint64_t k = 45; k < 80; ++k) {
    r.Offer(Command(k, 0, 46.0 + static_cast<double>(k - 45), /*w=*/7));
  }
  r.Poll(82.0);
  EXPECT_EQ(r.counters.source_instance.load(), 0);
  EXPECT_EQ(r.counters.failovers.load(), 2u);
  EXPECT_EQ(r.delivered.back().sample.stamp().instance(), 0);
  EXPECT_EQ(r.delivered.back().writer[15], 7);
}

// A reader on a longer rule (the recorder) that had not changed over when the new writer came:
// it changes over then, delivering the other's kept steps before any later one, none twice.
TEST(Standby, ARejoinBeforeAReaderChangedOverChangesItOverWithNoStepLost) {
  sdds::StandbyRule rule = TwoInstances();
  rule.failover_ns = 250 * kMs;  // the recorder's (StandbyRule::ForRecorder); rejoin_ns 10 ms
  sdds::StepGate<msg::ControlCommand> gate("ControlCommand", sdds::ValidationLimits::Of(S()),
                                           sdds::StepRule::kLockstep, false, rule);
  std::vector<std::pair<std::uint64_t, int>> got;
  sdds::ReaderCounters counters;
  auto offer = [&](const Rx& r) {
    std::string field;
    if (gate.Check(r, &field)) return;
    sdds::Route<msg::ControlCommand>(&gate, counters, r, [&](const Rx& x) {
      got.emplace_back(x.sample.stamp().seq(), x.sample.stamp().instance());
    });
  };
  for (std::uint64_t k = 0; k < 5; ++k) offer(Command(k, 0, static_cast<double>(k)));
  // Instance 0 dies after step 4; the standby's steps come late, in a burst at 25 ms, none
  // waiting the failover time before the new writer comes at 30 ms.
  for (std::uint64_t k = 0; k < 30; ++k) offer(Command(k, 1, 25.0 + 0.1 * static_cast<double>(k)));
  offer(Command(28, 0, 30.0, /*w=*/7));  // the rejoined writer, behind
  offer(Command(30, 1, 30.5));
  sdds::TakeOverIfDue(gate, counters, 31 * kMs, [&](const Rx& x) {
    got.emplace_back(x.sample.stamp().seq(), x.sample.stamp().instance());
  });
  offer(Command(31, 1, 31.0));
  ASSERT_EQ(got.size(), 32u);
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].first, k);
    EXPECT_EQ(got[k].second, k < 5 ? 0 : 1) << "step " << k;
  }
  EXPECT_EQ(counters.source_instance.load(), 1);
}

// The recorder's rule in lockstep, where the steps go as fast as the processes can (here
// 4 kHz): the standby's steps after a kill are kept until it changes over 0.25 s later, none
// lost (with the steps kept for realtime, 501, the oldest 500 were).
TEST(Standby, TheRecordersRuleInAFastLockstepRunKeepsEveryStepUntilItChangesOver) {
  const sim::Scenario s = S();
  sim::StandbySettings standby;
  standby.components = {"landing_controller"};
  const sdds::StandbyRule rule =
      sdds::StandbyRule::ForRecorder(s, standby, sdds::topics::kControlCommand, /*lockstep=*/true);
  ASSERT_EQ(rule.instances, 2);
  sdds::StepGate<msg::ControlCommand> gate("ControlCommand", sdds::ValidationLimits::Of(S()),
                                           sdds::StepRule::kAny, false, rule);
  sdds::ReaderCounters counters;
  Steps got;
  auto deliver = [&](const Rx& x) {
    got.emplace_back(x.sample.stamp().seq(), x.sample.stamp().instance());
  };
  auto offer = [&](const Rx& r) {
    std::string field;
    if (!gate.Check(r, &field)) sdds::Route<msg::ControlCommand>(&gate, counters, r, deliver);
  };
  for (std::uint64_t k = 0; k <= 1200; ++k) {
    const double t_ms = 0.25 * static_cast<double>(k);
    if (k <= 4) offer(Command(k, 0, t_ms));  // instance 0 dies after step 4
    offer(Command(k, 1, t_ms + 0.1));
    sdds::TakeOverIfDue(gate, counters, static_cast<std::int64_t>((t_ms + 0.2) * 1e6), deliver);
  }
  ASSERT_EQ(got.size(), 1201u);
  for (std::size_t k = 0; k < got.size(); ++k) {
    ASSERT_EQ(got[k].first, k);
    EXPECT_EQ(got[k].second, k <= 4 ? 0 : 1) << "step " << k;
  }
  EXPECT_EQ(counters.failovers.load(), 1u);
}

TEST(Standby, WithoutAStandbyASilentWritersLockIsKept) {
  sdds::StepGate<msg::ControlCommand> gate("ControlCommand", sdds::ValidationLimits::Of(S()),
                                           sdds::StepRule::kLockstep);
  std::string field;
  EXPECT_FALSE(gate.Check(Command(0, 0, 0.0), &field));
  EXPECT_EQ(gate.Check(Command(1, 0, 500.0, /*w=*/7), &field), sdds::Refusal::kForeignWriter);
}

TEST(Standby, WithoutAStandbyAnInstanceOneSampleIsRefused) {
  sdds::StepGate<msg::ControlCommand> gate("ControlCommand", sdds::ValidationLimits::Of(S()),
                                           sdds::StepRule::kLockstep);
  std::string field;
  EXPECT_EQ(gate.Check(Command(0, 1, 0.0), &field), sdds::Refusal::kForeignWriter);
  EXPECT_NE(field.find("runs no standby"), std::string::npos) << field;
  EXPECT_FALSE(gate.Check(Command(0, 0, 0.0), &field));
}

TEST(Standby, TheRuleOfATopicFollowsItsWritersStandby) {
  const sim::Scenario s = S();
  sim::StandbySettings st;
  st.components = {"landing_controller"};
  EXPECT_EQ(sdds::StandbyRule::Of(s, st, sim::topology::kControlCommand).instances, 2);
  EXPECT_EQ(sdds::StandbyRule::Of(s, st, sim::topology::kLandingStatus).instances, 2);
  EXPECT_EQ(sdds::StandbyRule::Of(s, st, sim::topology::kQuadrotorState).instances, 1);
  EXPECT_EQ(sdds::StandbyRule::Of(s, st, sim::topology::kDisturbanceEstimate).instances, 1);
  // One deadline: failsafe.deadline_periods control periods (10 ms at 1 kHz).
  EXPECT_EQ(sdds::StandbyRule::Of(s, st, sim::topology::kControlCommand).failover_ns, 10 * kMs);
  st.failover_s = 0.025;
  EXPECT_EQ(sdds::StandbyRule::Of(s, st, sim::topology::kControlCommand).failover_ns, 25 * kMs);
}

TEST(Standby, TheListsAreCheckedNamingWhatIsAllowed) {
  EXPECT_EQ(config::ParseStandbyList("landing_controller,disturbance_observer", "--standby"),
            (std::vector<std::string>{"landing_controller", "disturbance_observer"}));
  auto message = [](const std::string& text) {
    try {
      config::ParseStandbyList(text, "--standby");
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("quadrotor_plant").find("the plant is the vehicle itself"), std::string::npos);
  EXPECT_NE(message("landing_controller,landing_controller").find("named twice"),
            std::string::npos);
  EXPECT_NE(message("observer")
                .find("'observer' is not allowed: a standby runs for vessel_motion, "
                      "disturbance_observer, landing_controller"),
            std::string::npos);
  EXPECT_NE(message("").find("expected a list"), std::string::npos);
}

}  // namespace

// The change-over rule on times alone (dds/standby_rule.hpp), on constructed timelines: 10 ms
// failover, 200 ms startup grace.
TEST(FailoverRule, DueOnlyWhenAStepOfTheOtherWaitedAndTheInstanceInUseWasSilentAsLong) {
  const sdds::StandbyRule rule = TwoInstances();
  ASSERT_EQ(rule.failover_ns, 10 * kMs);
  // Nothing of the other kept: never due, however long the instance in use is silent.
  EXPECT_FALSE(sdds::FailoverDue(rule, {1000 * kMs, -1, 0}));
  // The instance in use silent since 0, the other's step waiting since 5 ms: due once that step
  // waited more than 10 ms (at 15 ms: not yet; 15.001: due, the silence 15.001 ms).
  EXPECT_FALSE(sdds::FailoverDue(rule, {15 * kMs, 5 * kMs, 0}));
  const auto due = sdds::FailoverDue(rule, {15 * kMs + 1000, 5 * kMs, 0});
  ASSERT_TRUE(due);
  EXPECT_EQ(*due, 15 * kMs + 1000);
  // A stall of both: the other's step waited 50 ms, but the instance in use sent a valid sample
  // 4 ms ago (it is late, not gone): not due.
  EXPECT_FALSE(sdds::FailoverDue(rule, {60 * kMs, 10 * kMs, 56 * kMs}));
  // The instance in use never heard: the other waits the startup grace, not the failover time.
  EXPECT_FALSE(sdds::FailoverDue(rule, {150 * kMs, 0, -1}));
  const auto grace = sdds::FailoverDue(rule, {201 * kMs, 0, -1});
  ASSERT_TRUE(grace);
  EXPECT_EQ(*grace, 201 * kMs);
}

TEST(FailoverRule, ANewWriterTakesAnInstanceOnlyAfterItsWriterWasSilentForTheRejoinTime) {
  sdds::StandbyRule rule = TwoInstances();
  rule.rejoin_ns = 10 * kMs;
  EXPECT_FALSE(sdds::RejoinTakes(rule, 109 * kMs, 100 * kMs));  // live: 9 ms since its last
  EXPECT_FALSE(sdds::RejoinTakes(rule, 110 * kMs, 100 * kMs));  // exactly the rejoin time
  const auto taken = sdds::RejoinTakes(rule, 111 * kMs, 100 * kMs);
  ASSERT_TRUE(taken);
  EXPECT_EQ(*taken, 11 * kMs);
  EXPECT_FALSE(sdds::RejoinTakes(rule, 500 * kMs, -1));  // never heard: nothing to take over
  sdds::StandbyRule single;
  EXPECT_FALSE(sdds::RejoinTakes(single, 500 * kMs, 100 * kMs));  // no standby: one writer
}
