// The flight-mode ladder and the deck bound (sim/failsafe.hpp), the controller in its modes
// and the plant's own hold (sim/roles.hpp), and the failsafe: section; links the roles alone.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "failsafe_fixture.hpp"
#include "shipland/sim/roles.hpp"
#include "text_fixture.hpp"

namespace {

using namespace shipland;
using namespace shipland::testing;

// --- the ladder ----------------------------------------------------------------------------------

sim::InputView Fresh(std::int64_t seq) {
  sim::InputView v;
  v.heard = true;
  v.age_s = 0.001;
  v.newest_seq = seq;
  return v;
}
sim::InputView Stale(std::int64_t seq, double age) {
  sim::InputView v = Fresh(seq);
  v.age_s = age;
  return v;
}

TEST(Ladder, EachStaleInputSendsItsModeAtOnceAndRecoveryWaitsForFreshSamples) {
  sim::FailsafeSettings f;
  f.recover_samples = 5;
  sim::FlightModeLadder ladder(f, 0.001);  // max age: the 50 ms deadline
  double t = 0.0;
  std::int64_t k = 0;
  auto step = [&](const sim::InputView& state, const sim::InputView& vessel,
                  const sim::InputView& estimate) {
    t += 0.001;
    return ladder.Update(t, {state, vessel, estimate});
  };
  auto fresh = [&] {
    ++k;
    return step(Fresh(k), Fresh(k), Fresh(k));
  };
  EXPECT_FALSE(fresh());
  EXPECT_EQ(ladder.mode(), sim::FlightMode::kTracking);
  // The estimate 51 ms old: NO_ESTIMATE on that very evaluation.
  ++k;
  auto tr = step(Fresh(k), Fresh(k), Stale(k, 0.051));
  ASSERT_TRUE(tr);
  EXPECT_EQ(tr->to, sim::FlightMode::kNoEstimate);
  EXPECT_NE(tr->cause.find("DisturbanceEstimate stale: age 0.051 s > 0.050 s"), std::string::npos)
      << tr->cause;
  // Fresh again: four samples are not enough, the fifth is.
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(fresh());
  EXPECT_EQ(ladder.mode(), sim::FlightMode::kNoEstimate);
  tr = fresh();
  ASSERT_TRUE(tr);
  EXPECT_EQ(tr->to, sim::FlightMode::kTracking);
  // The vessel stale: HOLD_CLEAR, and ABORT once it has been for abort_after_s.
  ++k;
  tr = step(Fresh(k), Stale(k, 0.06), Fresh(k));
  ASSERT_TRUE(tr);
  EXPECT_EQ(tr->to, sim::FlightMode::kHoldClear);
  const double since = t;
  while (t + 0.001 - since < f.abort_after_s) {
    ++k;
    EXPECT_FALSE(step(Fresh(k), Stale(k, 0.5), Fresh(k)));
  }
  ++k;
  tr = step(Fresh(k), Stale(k, 1.0), Fresh(k));
  ASSERT_TRUE(tr);
  EXPECT_EQ(tr->to, sim::FlightMode::kAbort);
  EXPECT_NE(tr->cause.find("abort_after_s"), std::string::npos) << tr->cause;
  // The plant's state stale is ABORT whatever else holds.
  sim::FlightModeLadder other(f, 0.001);
  tr = other.Update(1.0, {Stale(3, 0.2), Fresh(3), Fresh(3)});
  ASSERT_TRUE(tr);
  EXPECT_EQ(tr->to, sim::FlightMode::kAbort);
}

TEST(Ladder, ARefusalAmongFreshSamplesRestartsTheRecoveryCount) {
  sim::FailsafeSettings f;
  f.recover_samples = 3;
  sim::InputHealth h(0.05, f.recover_samples);
  EXPECT_FALSE(h.Update(Stale(0, 0.1)));
  EXPECT_FALSE(h.Update(Fresh(1)));
  EXPECT_FALSE(h.Update(Fresh(2)));
  sim::InputView refused = Fresh(3);
  refused.refused = 1;
  EXPECT_FALSE(h.Update(refused));
  sim::InputView v = Fresh(4);
  v.refused = 1;
  EXPECT_FALSE(h.Update(v));
  v.newest_seq = 5;
  EXPECT_FALSE(h.Update(v));
  v.newest_seq = 6;
  EXPECT_TRUE(h.Update(v));
  // A writer that jumps a thousand steps after a stall has sent one sample, not a thousand.
  EXPECT_FALSE(h.Update(Stale(6, 2.0)));
  v.newest_seq = 1006;
  EXPECT_FALSE(h.Update(v));
}

TEST(Ladder, DivergenceLatchesAbort) {
  sim::FailsafeSettings f;
  sim::FlightModeLadder ladder(f, 0.001);
  auto tr = ladder.Diverged(2.0, "|psi_e| = 28.5 rad > 6.3");
  ASSERT_TRUE(tr);
  EXPECT_EQ(tr->to, sim::FlightMode::kAbort);
  EXPECT_FALSE(ladder.Update(2.1, {Fresh(1), Fresh(1), Fresh(1)}));
  EXPECT_EQ(ladder.mode(), sim::FlightMode::kAbort);
  core::RelativeState rel;
  rel.e1[3] = 28.5;
  EXPECT_NE(sim::OutsideEnvelope(f.relative, rel).find("psi_e"), std::string::npos);
  rel.e1[3] = kNaN;
  EXPECT_EQ(sim::OutsideEnvelope(f.relative, rel), "the relative state is not finite");
}

TEST(DeckBound, GrowsWithAgeAtTheRecentHeaveRateUpToThePeakToPeak) {
  sim::FailsafeSettings f;
  f.heave_margin_m = 0.1;
  sim::DeckBound deck(f);
  EXPECT_FALSE(deck.known());
  core::VesselKinematics v;
  for (int i = 0; i <= 100; ++i) {  // 1 s of heave 0.2 sin(2 pi t): rate up to 1.26 m/s
    const double t = 0.01 * i;
    v.z2_m = 0.2 * std::sin(2 * M_PI * t);
    v.w2_mps = 0.4 * M_PI * std::cos(2 * M_PI * t);
    v.psi2_rad = 2.0;
    deck.Add(t, v);
  }
  const double last = v.z2_m;
  EXPECT_NEAR(deck.HighestHeave(1.0), last + 0.1, 1e-12);
  EXPECT_NEAR(deck.HighestHeave(1.1), last + 0.4 * M_PI * 0.1 + 0.1, 1e-9);
  EXPECT_NEAR(deck.HighestHeave(10.0), last + 0.4 + 0.1, 1e-9);  // peak to peak
  const core::VesselKinematics held = deck.HeldDeck(10.0);
  EXPECT_EQ(held.psi2_rad, 2.0);
  EXPECT_EQ(held.w2_mps, 0.0);
  EXPECT_EQ(held.r2_radps, 0.0);
}

TEST(Ladder, NoEstimateDecaysTheLastGoodEstimateToZero) {
  sim::FailsafeSettings f;
  f.estimate_decay_s = 2.0;
  EXPECT_EQ(sim::EstimateDecay(f, 0.0), 1.0);
  EXPECT_EQ(sim::EstimateDecay(f, 1.0), 0.5);
  EXPECT_EQ(sim::EstimateDecay(f, 5.0), 0.0);
}

// --- the controller and the plant in their failsafes --------------------------------------------

TEST(ControllerModes, FreshInputsAreThePapersLawExactly) {
  sim::ControllerRole stateful(S());
  const sim::ControllerRole plain(S());
  sim::QuadrotorPlantRole plant(S());
  sim::VesselMotionRole vessel(S());
  const sim::QuadrotorSample q = plant.Output(0);
  const core::VesselKinematics v = vessel.Output(0)->kinematics;
  const core::Vec4 Dhat(0.1, -0.2, 0.3, 0.05);
  sim::ControllerRole::Inputs in;
  in.now_s = 0.0;
  in.views = sim::ControllerRole::FreshViews(0);
  in.q = &q;
  in.vessel = &v;
  in.vessel_new = true;
  sim::EstimateSample e;  // of step 0, not the step before q's: its own D_hat is used
  e.Dhat = Dhat;
  in.estimate = &e;
  std::optional<sim::ModeTransition> t;
  const sim::CommandSample a = stateful.Step(in, &t);
  const sim::CommandSample b = plain.Step(q, v, Dhat);
  EXPECT_FALSE(t);
  EXPECT_EQ(a.mode, sim::FlightMode::kTracking);
  EXPECT_TRUE(a.control.U == b.control.U);
  EXPECT_TRUE(a.control.U0 == b.control.U0);
}

TEST(ControllerModes, HoldClearClimbsLevelAboveTheHeldDeckAndAbortHigher) {
  const sim::ControllerRole controller(S());
  sim::QuadrotorPlantRole plant(S());
  sim::QuadrotorSample q = plant.Output(0);  // 0.5 m, tilted 9.7 deg
  core::VesselKinematics deck;
  deck.z2_m = 0.0;
  deck.psi2_rad = 2.0;
  const sim::CommandSample hold =
      controller.StepInMode(sim::FlightMode::kHoldClear, q, deck, core::Vec4::Zero());
  const sim::CommandSample abort =
      controller.StepInMode(sim::FlightMode::kAbort, q, deck, core::Vec4::Zero());
  // Below the hold height (1 m by default): more than hover thrust, and more still for ABORT.
  EXPECT_GT(hold.control.U0[0], S().quadrotor.gravity_mps2);
  EXPECT_GT(abort.control.U0[0], hold.control.U0[0]);
  EXPECT_EQ(hold.mode, sim::FlightMode::kHoldClear);
  // Level, still and at the hold height above the deck, heading the deck's: it hovers.
  q.state = core::QuadrotorState{};
  q.state.p_E_m[2] = S().failsafe.hold_clearance_m;
  q.state.eta_rad[2] = 2.0;
  const sim::CommandSample still =
      controller.StepInMode(sim::FlightMode::kHoldClear, q, deck, core::Vec4::Zero());
  EXPECT_NEAR(still.control.U0[0], S().quadrotor.gravity_mps2, 1e-9);
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(still.control.U0[i], 0.0, 1e-9) << i;
}

TEST(ControllerModes, LeavingTheRelativeEnvelopeLatchesAbortAndClimbs) {
  sim::Scenario s = S();
  s.failsafe.relative.max_abs_heading_error_rad = 1.0;  // psi_e(0) = -2 rad is outside
  sim::ControllerRole controller(s);
  sim::QuadrotorPlantRole plant(s);
  sim::VesselMotionRole vessel(s);
  const sim::QuadrotorSample q = plant.Output(0);
  const core::VesselKinematics v = vessel.Output(0)->kinematics;
  const core::Vec4 Dhat = core::Vec4::Zero();
  sim::ControllerRole::Inputs in;
  in.views = sim::ControllerRole::FreshViews(0);
  in.q = &q;
  in.vessel = &v;
  in.vessel_new = true;
  sim::EstimateSample e;  // of step 0, not the step before q's: its own D_hat is used
  e.Dhat = Dhat;
  in.estimate = &e;
  std::optional<sim::ModeTransition> t;
  const sim::CommandSample c = controller.Step(in, &t);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->to, sim::FlightMode::kAbort);
  EXPECT_NE(t->cause.find("diverged: |psi_e| = 2 rad > 1"), std::string::npos) << t->cause;
  EXPECT_EQ(c.mode, sim::FlightMode::kAbort);
  EXPECT_GT(c.control.U0[0], s.quadrotor.gravity_mps2);  // climbing to the abort height
  in.now_s = 1.0;
  controller.Step(in, &t);
  EXPECT_FALSE(t);  // latched
  EXPECT_EQ(controller.mode(), sim::FlightMode::kAbort);
}

TEST(PlantFailsafe, TheAutopilotHoldLevelsTheVehicleAndHoldsItsHeight) {
  sim::Scenario s = S();
  s.quadrotor_initial.V_B_mps = core::Vec3::Zero();
  s.quadrotor_initial.Omega_B_radps = core::Vec3::Zero();
  sim::QuadrotorPlantRole plant(s);
  for (std::int64_t k = 0; k < 5000; ++k) plant.Advance(k, plant.AutopilotHold(0.5), -1, true);
  const sim::QuadrotorSample q = plant.Output(5000);
  EXPECT_TRUE(q.autopilot_hold);
  EXPECT_TRUE(plant.finite());
  EXPECT_LT(std::abs(q.state.eta_rad[0]), 0.01);  // from 9.7 deg to level
  EXPECT_LT(std::abs(q.state.eta_rad[1]), 0.01);
  EXPECT_NEAR(q.state.p_E_m[2], 0.5, 0.05);  // it holds the altitude it engaged at
}

// --- topic faults and the schedule's format
// -------------------------------------------------------

TEST(Faults, TheScheduleIsReadWithEveryMistakeNamed) {
  using shipland::testing::RefusalOf;
  const std::string paper =
      shipland::testing::ReadText(std::string(SHIPLAND_SOURCE_DIR) + "/configs/paper.yaml");
  auto with = [&](const std::string& faults) {
    return config::LoadScenarioText(paper + "\nfaults:\n" + faults, "s.yaml");
  };
  const auto c = with(
      "  - {kind: corrupt, topic: VesselState, field: z2_m, at_s: 3, duration_s: 1}\n"
      "  - {kind: freeze, target: vessel_motion, at_s: 1, duration_s: 2}\n");
  ASSERT_EQ(c.faults.size(), 2u);
  EXPECT_EQ(c.faults[0].kind, config::FaultSpec::Kind::kFreeze);  // in time order
  EXPECT_EQ(c.faults[1].topic, "shipland/vessel_state");
  EXPECT_EQ(c.faults[0].Describe(), "freeze vessel_motion at 1 s for 2 s");
  const std::pair<const char*, const char*> refused[] = {
      {"  - {kind: melt, target: vessel_motion, at_s: 1}\n", "kind: 'melt' is not allowed"},
      {"  - {kind: freeze, target: radar, at_s: 1, duration_s: 1}\n", "target"},
      {"  - {kind: drop, topic: Weather, at_s: 1, duration_s: 1}\n", "'Weather' is not a topic"},
      {"  - {kind: freeze, target: vessel_motion, at_s: 1}\n", "duration_s"},
      {"  - {kind: kill, target: vessel_motion, at_s: -1}\n", "at_s"},
  };
  for (const auto& [faults, says] : refused) {
    EXPECT_NE(RefusalOf([&] { with(faults); }).find(says), std::string::npos) << faults;
  }
  EXPECT_NE(RefusalOf([&] { with("  kill: now\n"); }).find("expected a list of faults"),
            std::string::npos);
}

TEST(Faults, AScheduleFileHoldsOneKey) {
  using shipland::testing::RefusalOf;
  const std::string path = ::testing::TempDir() + "shipland_faults.yaml";
  std::ofstream(path) << "faults:\n  - {kind: kill, target: quadrotor_plant, at_s: 2}\n";
  const auto faults = config::LoadFaultsFile(path);
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].Describe(), "kill quadrotor_plant at 2 s");
  std::ofstream(path) << "faults: []\nextra: 1\n";
  EXPECT_NE(RefusalOf([&] { config::LoadFaultsFile(path); }).find("extra"), std::string::npos);
  std::ofstream(path) << "- {kind: kill}\n";
  EXPECT_NE(RefusalOf([&] { config::LoadFaultsFile(path); }).find("one key, faults:"),
            std::string::npos);
}

TEST(Faults, TheFailsafeSectionSetsWhatItNamesAndRefusesTheRest) {
  using shipland::testing::RefusalOf;
  const std::string paper =
      shipland::testing::ReadText(std::string(SHIPLAND_SOURCE_DIR) + "/configs/paper.yaml");
  const auto c = config::LoadScenarioText(
      paper + "\nfailsafe:\n  hold_clearance_m: 0.3\n  envelope: {max_abs_heave_m: 5}\n", "s.yaml");
  EXPECT_EQ(c.scenario.failsafe.hold_clearance_m, 0.3);
  EXPECT_EQ(c.scenario.failsafe.envelope.max_abs_heave_m, 5.0);
  EXPECT_EQ(c.scenario.failsafe.abort_height_m, 3.0);  // the default
  EXPECT_NE(RefusalOf([&] {
              config::LoadScenarioText(paper + "\nfailsafe:\n  hold_gain_per_s: 0\n", "s.yaml");
            }).find("hold_gain_per_s"),
            std::string::npos);
  EXPECT_NE(RefusalOf([&] {
              config::LoadScenarioText(paper + "\nfailsafe:\n  hold_clearance: 1\n", "s.yaml");
            }).find("hold_clearance"),
            std::string::npos);
}

}  // namespace
