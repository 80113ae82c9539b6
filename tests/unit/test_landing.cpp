// Touchdown and contact (core/contact.hpp, docs/modelling.md L4) and the landing's phases
// (sim/landing.hpp, L5): the gear never goes through the deck, touches down once, and the
// vehicle then rests on the deck and moves with it; a calm-water descent touches down at the
// commanded speed; a failsafe during the final descent is a wave-off that climbs back to the
// hold and lands at the next attempt.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "shipland/config/scenario_config.hpp"
#include "shipland/core/checks.hpp"
#include "shipland/core/contact.hpp"
#include "shipland/sim/landing.hpp"
#include "shipland/sim/simulator.hpp"
#include "text_fixture.hpp"

namespace core = shipland::core;
namespace sim = shipland::sim;

namespace {

// configs/sea_state_4.yaml (its gear) with a landing from a 3 m hold at t = 2 s and no loop over
// the deck unless landing_extra asks for one, over horizon_s.
shipland::config::ScenarioConfig Landing(double horizon_s, const std::string& landing_extra = "") {
  const std::string src = SHIPLAND_SOURCE_DIR;
  std::string text = shipland::testing::ReadText(src + "/configs/sea_state_4.yaml");
  text = shipland::testing::Replaced(text, "horizon_s: 180.0",
                                     "horizon_s: " + std::to_string(horizon_s));
  // The shipped file's gear, its landing replaced: no loop over the deck unless asked for.
  text = text.substr(0, text.find("\nlanding:") + 1);
  text += "landing: {hold_height_m: 3.0, descent_start_s: 2.0" + landing_extra + "}\n";
  return shipland::config::LoadScenarioText(text, src + "/configs/landing.yaml");
}

// The deck of a step's record, as the plant's gear meets it.
core::DeckPose DeckOf(const sim::StepRecord& r) {
  sim::VesselSample v;
  v.t_s = r.t_s;
  v.state = r.vessel;
  v.kinematics = r.vessel_kinematics;
  v.deck = r.deck;
  return sim::DeckTrackOf(v).At(r.t_s);
}

}  // namespace

// A ship at rest in a sea-state-4 sea (heave, roll and pitch), the quadrotor level above its
// reference point: it descends, touches down once, never sinks into the deck by more than the
// gear's compression, and then moves with the deck.
TEST(Contact, NeverThroughTheDeckOneTouchdownThenTheVehicleFollowsTheDeck) {
  auto cfg = Landing(25.0);
  sim::Scenario& s = cfg.scenario;
  s.sensor.on = false;
  s.vessel.tau_x_N = 0.0;
  s.vessel_initial.u2_mps = 0.0;
  s.quadrotor_initial.eta_rad.setZero();
  s.quadrotor_initial.V_B_mps.setZero();
  s.quadrotor_initial.Omega_B_radps.setZero();
  const core::GearContact gear(s.gear.params, s.quadrotor, s.sim.plant_dt_s);
  sim::Simulator simulator(s);
  int flips = 0;
  bool on = false;
  double deepest = 1.0, worst_rest = 0.0, fastest_slip = 0.0, deck_moved = 0.0;
  double t_touch = -1.0;
  for (;;) {
    const sim::StepRecord& r = simulator.record();
    const core::DeckPose deck = DeckOf(r);
    const double clearance = gear.Clearance(r.quadrotor, deck);
    deepest = std::min(deepest, clearance);
    if (r.on_deck != on) {
      ++flips;
      on = r.on_deck;
      t_touch = r.t_s;
    }
    if (on && r.t_s > t_touch + 3.0) {
      // At rest on the deck: the gear within its static compression, the vehicle moving with
      // the deck point under it.
      worst_rest = std::max(worst_rest, std::abs(clearance));
      const core::Vec3 v = core::BodyToEarth(r.quadrotor.eta_rad) * r.quadrotor.V_B_mps;
      fastest_slip = std::max(fastest_slip, (v - deck.PointVelocity(r.quadrotor.p_E_m)).norm());
      deck_moved = std::max(deck_moved, std::abs(r.vessel_kinematics.w2_mps));
    }
    if (simulator.Done()) break;
    simulator.Advance();
  }
  ASSERT_EQ(flips, 1) << "one touchdown, and on the deck for good";
  ASSERT_TRUE(simulator.touchdown().has_value());
  EXPECT_NEAR(simulator.touchdown()->t_s, t_touch, 2e-3);
  const double static_mm =
      s.quadrotor.mass_kg * s.quadrotor.gravity_mps2 / (4 * s.gear.params.stiffness_N_per_m) * 1e3;
  std::printf(
      "touchdown at %.3f s, sink %.3f m/s; deepest %.1f mm (static %.1f mm); at rest "
      "within %.1f mm, slip at most %.3f m/s while the deck heaved at up to %.2f m/s\n",
      t_touch, simulator.touchdown()->sink_speed_mps, -deepest * 1e3, static_mm, worst_rest * 1e3,
      fastest_slip, deck_moved);
  EXPECT_GT(deepest, -0.02) << "the gear went into the deck";
  EXPECT_LT(worst_rest, 0.01);
  EXPECT_LT(fastest_slip, 0.05);
  EXPECT_GT(deck_moved, 0.3) << "a deck that does not move proves nothing";
}

// Over calm water the descent's touchdown is at the reference's touchdown speed.
TEST(Contact, ACalmWaterDescentTouchesDownAtTheCommandedSpeed) {
  for (const double speed : {0.3, 0.6}) {
    auto cfg = Landing(20.0, ", touchdown_speed_mps: " + std::to_string(speed));
    cfg.scenario.waves.on = false;
    cfg.scenario.sensor.on = false;
    sim::Simulator simulator(cfg.scenario);
    while (!simulator.Done()) simulator.Advance();
    ASSERT_TRUE(simulator.touchdown().has_value()) << speed;
    const auto& t = *simulator.touchdown();
    std::printf("commanded %.2f m/s: touchdown at %.3f s at %.4f m/s\n", speed, t.t_s,
                t.sink_speed_mps);
    EXPECT_NEAR(t.sink_speed_mps, speed, 0.1 * speed);
    EXPECT_EQ(simulator.record().phase, sim::LandingPhase::kTouchdown);
  }
}

TEST(Contact, GearTooStiffForThePlantStepIsRefused) {
  core::GearParams g;
  g.stiffness_N_per_m = 1e6;
  const core::QuadrotorParams q;
  try {
    core::GearContact c(g, q, 0.001);
    FAIL() << "accepted";
  } catch (const core::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("plant step"), std::string::npos) << e.what();
  }
  const std::string src = SHIPLAND_SOURCE_DIR;
  std::string text = shipland::testing::ReadText(src + "/configs/sea_state_4.yaml");
  text = shipland::testing::Replaced(text, "quadrotor:\n",
                                     "quadrotor:\n  gear: {stiffness_N_per_m: 1.0e6}\n");
  try {
    shipland::config::LoadScenarioText(text, "stiff.yaml");
    FAIL() << "accepted";
  } catch (const shipland::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("stiff.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("quadrotor.gear"), std::string::npos) << e.what();
  }
}

// The phases on a constructed run: hold, descent, final, a failsafe there (wave-off), the
// climb back to the hold (continuous, with its derivatives), a second descent, touchdown.
TEST(Phases, AFailsafeInTheFinalDescentIsAWaveOffAndTheNextAttemptLands) {
  auto cfg = Landing(60.0, ", retry_after_s: 2.0");
  const sim::Scenario& s = cfg.scenario;
  sim::LandingGuidance g(s);
  using P = sim::LandingPhase;
  using M = sim::FlightMode;
  const double dt = 0.001;
  double t = 0.0;
  auto run_until = [&](P phase, M mode, bool on_deck, double limit_s) {
    while (g.phase() != phase && t < limit_s) {
      t += dt;
      g.Update(t, mode, on_deck, g.ReferenceAt(t).z);
    }
    return g.phase() == phase;
  };
  EXPECT_EQ(g.phase(), P::kHold);
  EXPECT_DOUBLE_EQ(g.ReferenceAt(1.0).z, 3.0);
  ASSERT_TRUE(run_until(P::kDescend, M::kTracking, false, 10.0));
  EXPECT_NEAR(t, 2.0, dt);
  ASSERT_TRUE(run_until(P::kFinal, M::kTracking, false, 20.0));
  EXPECT_LT(g.ReferenceAt(t).z, s.landing.final_height_m);
  // The vessel goes stale: the ladder holds clear; the landing is waved off.
  t += dt;
  const auto wave = g.Update(t, M::kHoldClear, false, 0.8);
  ASSERT_TRUE(wave.has_value());
  EXPECT_EQ(wave->to, P::kWaveOff);
  EXPECT_EQ(g.wave_offs(), 1);
  // While the failsafe lasts, nothing descends; once TRACKING is back, the climb starts from
  // where the quadrotor is.
  for (int i = 0; i < 500; ++i) {
    t += dt;
    g.Update(t, M::kHoldClear, false, 0.8);
    EXPECT_EQ(g.phase(), P::kWaveOff);
  }
  t += dt;
  g.Update(t, M::kTracking, false, 0.8);
  EXPECT_NEAR(g.ReferenceAt(t).z, 0.8, 1e-9);
  const double climb_start = t;
  double top_speed = 0.0, top_acc = 0.0;
  while (g.phase() == P::kWaveOff && t < climb_start + 30.0) {
    const double h = 1e-5;
    const auto a = g.ReferenceAt(t - h), b = g.ReferenceAt(t + h), m = g.ReferenceAt(t);
    if (t - h > climb_start) {
      EXPECT_NEAR((b.z - a.z) / (2 * h), m.z_dot, 1e-6);
      EXPECT_NEAR((b.z_dot - a.z_dot) / (2 * h), m.z_ddot, 1e-4);
    }
    top_speed = std::max(top_speed, m.z_dot);
    top_acc = std::max(top_acc, std::abs(m.z_ddot));
    t += dt;
    g.Update(t, M::kTracking, false, m.z);
  }
  ASSERT_EQ(g.phase(), P::kHold) << "back at the hold";
  EXPECT_NEAR(g.ReferenceAt(t).z, 3.0, 1e-9);
  EXPECT_LE(top_speed, s.landing.descent.descent_speed_mps + 1e-9);
  EXPECT_LE(top_acc, s.landing.descent.max_accel_mps2 + 1e-9);
  // The next descent after retry_after_s, then the gear on the deck: touchdown, for good.
  const double back = t;
  ASSERT_TRUE(run_until(P::kDescend, M::kTracking, false, back + 10.0));
  EXPECT_NEAR(t - back, 2.0, 2 * dt);
  EXPECT_EQ(g.descents(), 2);
  EXPECT_NEAR(g.ReferenceAt(t).z, 3.0, 1e-6) << "the second descent starts at the hold";
  ASSERT_TRUE(run_until(P::kFinal, M::kTracking, false, t + 20.0));
  t += dt;
  ASSERT_TRUE(g.Update(t, M::kTracking, true, 0.2).has_value());
  EXPECT_EQ(g.phase(), P::kTouchdown);
  t += dt;
  g.Update(t, M::kAbort, true, 0.2);
  EXPECT_EQ(g.phase(), P::kTouchdown) << "on the deck, a failsafe waves nothing off";
  EXPECT_EQ(g.wave_offs(), 1);
}

// Over the deck (sim/over_deck.hpp, docs/modelling.md L6): the ship under way at 5 m/s and
// turning, calm water; the quadrotor catches up and then holds over the landing point, an
// offset one too, and lands on it.
TEST(OverDeck, HoldsOverTheLandingPointOfAShipUnderWayAndTurning) {
  for (const double offset_m : {0.0, 2.0}) {
    auto cfg = Landing(40.0, ", point_m: [" + std::to_string(offset_m) + ", 1.0], horizontal: {}");
    cfg.scenario.landing.descent_start_s = 30.0;
    sim::Scenario& s = cfg.scenario;
    s.waves.on = false;
    s.sensor.on = false;
    s.vessel.tau_z_Nm = 50.0;  // a turn at 0.2 rad/s
    sim::Simulator simulator(s);
    double worst = 0.0, turn = 0.0, speed = 0.0;
    for (;;) {
      const sim::StepRecord& r = simulator.record();
      if (r.t_s > 15.0 && !r.on_deck) {
        worst = std::max(worst, std::hypot(r.quadrotor.p_E_m.x() - r.landing_point_E.x(),
                                           r.quadrotor.p_E_m.y() - r.landing_point_E.y()));
        turn = std::max(turn, std::abs(r.vessel.r2_radps));
        speed = std::max(speed, std::hypot(r.vessel.u2_mps, r.vessel.v2_mps));
      }
      if (simulator.Done()) break;
      simulator.Advance();
    }
    ASSERT_TRUE(simulator.touchdown().has_value()) << offset_m;
    std::printf(
        "point (%.0f, 1) m: ship at %.2f m/s turning at %.3f rad/s; held within %.3f m "
        "from 15 s; touchdown miss %.3f m at %.3f m/s\n",
        offset_m, speed, turn, worst, simulator.touchdown()->miss_distance_m,
        simulator.touchdown()->sink_speed_mps);
    EXPECT_GT(speed, 4.5);
    EXPECT_GT(turn, 0.05);
    EXPECT_LT(worst, 0.1);
    EXPECT_TRUE(simulator.touchdown()->within_limits()) << simulator.touchdown()->outside;
  }
}

// controller.anti_windup (docs/modelling.md L7): a climb of 5 m on the paper's thrust bound
// (barely above g) saturates U1 for seconds; without the compensation the observer takes the
// saturation's deficit into D_hat and the quadrotor overshoots by metres when it ends, with it
// the climb ends on the reference.
TEST(Saturation, AntiWindupEndsTheOvershootOfASaturatedClimb) {
  double overshoot[2] = {0, 0}, saturated[2] = {0, 0};
  for (const bool aw : {false, true}) {
    auto cfg = Landing(30.0);
    sim::Scenario& s = cfg.scenario;
    s.landing = sim::LandingSettings{};  // no landing: the constant reference
    s.waves.on = false;
    s.sensor.on = false;
    s.controller.k1[0] = 1.0;
    s.controller.k2[0] = 2.0;
    s.controller.bounds.upper[0] = 10.3;
    s.reference.e1d[0] = 8.0;  // from 3 m
    s.anti_windup = aw;
    sim::Simulator simulator(s);
    std::int64_t steps = 0, clipped = 0;
    for (;;) {
      const sim::StepRecord& r = simulator.record();
      overshoot[aw] = std::max(overshoot[aw], r.rel.e1[0] - 8.0);
      clipped += r.control.saturated_mask & 1;
      ++steps;
      if (simulator.Done()) break;
      simulator.Advance();
    }
    saturated[aw] = static_cast<double>(clipped) / static_cast<double>(steps);
    EXPECT_NEAR(simulator.record().rel.e1[0], 8.0, 0.05) << "anti_windup " << aw;
  }
  std::printf("overshoot %.3f m without, %.3f m with anti-windup; U1 clipped %.1f %% / %.1f %%\n",
              overshoot[0], overshoot[1], 100 * saturated[0], 100 * saturated[1]);
  EXPECT_GT(saturated[1], 0.05) << "the climb saturates";
  EXPECT_GT(overshoot[0], 1.0) << "the paper's law winds up";
  EXPECT_LT(overshoot[1], 0.1);
}

// Realtime: the vessel numbers its steps (and times) from its own start, so the plant takes a
// sample's deck as of its own step time when it arrives, not as of the sample's time.
TEST(Contact, ARealtimeDeckSampleIsExtrapolatedFromWhenItArrived) {
  auto cfg = Landing(10.0);
  sim::Scenario& s = cfg.scenario;
  s.waves.on = false;  // the deck is the one sample below
  s.quadrotor_initial = core::QuadrotorState{};
  s.quadrotor_initial.p_E_m.z() = 1.0 + s.gear.params.height_m + 0.05;  // 5 cm above the deck
  sim::VesselSample v;
  v.t_s = 0.0;  // the vessel's own time: it started 5 s after the plant
  v.state.z2_m = 1.0;
  v.state.w2_mps = 1.0;  // heaving up at 1 m/s
  v.kinematics.z2_m = 1.0;
  v.kinematics.w2_mps = 1.0;
  for (const bool as_of : {true, false}) {
    sim::QuadrotorPlantRole plant(s);
    if (as_of) {
      plant.SeeDeck(v, 5.0);
    } else {
      plant.SeeDeck(v);
    }
    plant.Advance(5000, plant.HoverInput(), 0);  // t = 5.000 -> 5.001 s
    // As of its arrival the deck rose 1 mm; as of its own time it would be 5 m higher.
    EXPECT_EQ(plant.on_deck(), !as_of) << "as_of " << as_of;
  }
}

// A deck sample that stops coming (vessel_motion frozen in realtime) is not extrapolated for
// ever: past DeckTrack::kHoldAfterS the deck rests where it was then.
TEST(Contact, AStaleDeckSampleIsHeldNotExtrapolatedForEver) {
  core::DeckTrack d;
  d.z2_m = 1.0;
  d.w2_mps = 1.0;
  d.heave_acc_mps2 = 2.0;
  d.u2_mps = 5.0;
  const double hold = core::DeckTrack::kHoldAfterS;
  EXPECT_NEAR(d.At(0.05).origin_E.z(), 1.0 + 0.05 + 0.5 * 2.0 * 0.05 * 0.05, 1e-12);
  const core::DeckPose at_hold = d.At(hold), later = d.At(10.0);
  EXPECT_NEAR(later.origin_E.z(), at_hold.origin_E.z(), 1e-12) << "not 1 + 10 + 100 m";
  EXPECT_NEAR(later.origin_E.x(), at_hold.origin_E.x(), 1e-12);
  EXPECT_EQ(later.velocity_E.norm(), 0.0);
  // A sample taken where t0 + kHoldAfterS less t0 rounds above kHoldAfterS (found by a realtime
  // plant whose vessel had stopped: the hold called itself until the stack ran out).
  core::DeckTrack late = d;
  late.t0_s = 18.3;
  ASSERT_GT((late.t0_s + hold) - late.t0_s, hold);
  EXPECT_EQ(late.At(late.t0_s + 1.0).velocity_E.norm(), 0.0);
  EXPECT_NEAR(late.At(late.t0_s + 1.0).origin_E.z(), at_hold.origin_E.z(), 1e-12);
}
