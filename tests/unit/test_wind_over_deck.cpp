// The quadrotor over a deck in wind (docs/modelling.md L6a, M14, M15): the loop's horizontal
// disturbance observer follows a step gust within its bandwidth and holds the vehicle over the
// landing point where the PD loop alone is blown off it; a wind over the deck blows from the
// ship's bow whatever its heading; the shipped sea state 4 in wind lands.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "shipland/config/scenario_config.hpp"
#include "shipland/core/plant.hpp"
#include "shipland/sim/over_deck.hpp"
#include "shipland/sim/simulator.hpp"
#include "shipland/sim/summary.hpp"
#include "text_fixture.hpp"

namespace sim = shipland::sim;

namespace {

// configs/sea_state_4.yaml in calm water, held over the landing point at 3 m (no descent within
// the horizon), with drag and a still mean wind that a 6 m/s gust from the beam joins at 20 s
// (rising over 0.3 s) when gust_mps is not 0.
sim::Scenario HeldInAGust(double gust_mps, double observer_gain) {
  const std::string src = SHIPLAND_SOURCE_DIR;
  std::string text = shipland::testing::ReadText(src + "/configs/sea_state_4.yaml");
  text = shipland::testing::Replaced(text, "horizon_s: 180.0", "horizon_s: 40.0");
  text = shipland::testing::Replaced(text, "  gear: {}", "  gear: {}\n  drag: {}");
  text = shipland::testing::Replaced(
      text, "disturbance:\n",
      "disturbance:\n  wind: {speed_mps: 0, from_deg: 0, turbulence_intensity: 0, gust: "
      "{speed_mps: " +
          std::to_string(gust_mps) + ", from_deg: 90, start_s: 20, rise_s: 0.3}}\n");
  text = text.substr(0, text.find("\nlanding:") + 1);
  text +=
      "landing: {hold_height_m: 3.0, descent_start_s: 100.0, horizontal: "
      "{observer_gain_per_s: " +
      std::to_string(observer_gain) + "}}\n";
  sim::Scenario s =
      shipland::config::LoadScenarioText(text, src + "/configs/landing.yaml").scenario;
  s.waves.on = false;
  s.sensor.on = false;
  s.estimator.on = false;
  return s;
}

struct GustRun {
  double step = 0.0;              // the truth's change over the gust, m/s^2 (E y)
  double taken_at_tau = 0.0;      // the share of it the estimate has 1 / L after the rise
  double error_after_5tau = 0.0;  // |d_hat - d| / step, 5 / L after the rise
  double worst_offset_m = 0.0;    // from the landing point after the gust
  double final_offset_m = 0.0;    // at the end
};

GustRun Fly(double gust_mps, double L) {
  sim::Simulator simulator(HeldInAGust(gust_mps, L));
  GustRun out;
  double before = 0.0, before_hat = 0.0;
  const double rise_end = 20.3;
  for (;;) {
    const sim::StepRecord& r = simulator.record();
    const double offset = std::hypot(r.quadrotor.p_E_m.x() - r.landing_point_E.x(),
                                     r.quadrotor.p_E_m.y() - r.landing_point_E.y());
    if (std::abs(r.t_s - 19.9) < 1e-9) {
      before = r.horizontal_D[1];
      before_hat = r.horizontal_Dhat[1];
    }
    if (std::abs(r.t_s - 30.0) < 1e-9) out.step = r.horizontal_D[1] - before;
    if (L > 0 && std::abs(r.t_s - (rise_end + 1.0 / L)) < 5e-4) {
      out.taken_at_tau = r.horizontal_Dhat[1] - before_hat;
    }
    if (L > 0 && std::abs(r.t_s - (rise_end + 5.0 / L)) < 5e-4) {
      out.error_after_5tau = r.horizontal_Dhat[1] - r.horizontal_D[1];
    }
    if (r.t_s > 20.0) out.worst_offset_m = std::max(out.worst_offset_m, offset);
    out.final_offset_m = offset;
    if (simulator.Done()) break;
    simulator.Advance();
  }
  out.taken_at_tau /= out.step;
  out.error_after_5tau = std::abs(out.error_after_5tau / out.step);
  return out;
}

}  // namespace

// A 6 m/s step gust from the beam on a quadrotor held over a ship under way: the observer has
// taken 1 - exp(-1) of the truth's step one time constant after the gust's rise (within 0.5 to
// 0.8 for the rise and the loop's own motion), is within 10 % of the truth five time constants
// on, and keeps the vehicle within 0.3 m of the landing point (measured 0.20), back within 5 cm
// at the end (0.022: the turn's own residual); without the observer the same gust pushes it off
// by more than 0.3 m for good (1.02).
TEST(WindOverDeck, TheHorizontalObserverFollowsAStepGustWithinItsBandwidth) {
  const GustRun with = Fly(6.0, 3.0), without = Fly(6.0, 0.0);
  std::printf(
      "step gust: truth +%.3f m/s^2; observed %.2f of it at 1/L, error %.3f of it at 5/L; "
      "offset worst %.3f m, final %.3f m (without the observer: worst %.3f m, final %.3f m)\n",
      with.step, with.taken_at_tau, with.error_after_5tau, with.worst_offset_m, with.final_offset_m,
      without.worst_offset_m, without.final_offset_m);
  EXPECT_GT(std::abs(with.step), 0.3) << "the gust must push the vehicle";
  EXPECT_GT(with.taken_at_tau, 0.5);
  EXPECT_LT(with.taken_at_tau, 0.8);
  EXPECT_LT(with.error_after_5tau, 0.1);
  EXPECT_LT(with.worst_offset_m, 0.3);
  EXPECT_LT(with.final_offset_m, 0.05);
  EXPECT_GT(without.final_offset_m, 0.3);
}

// A wind over the deck of 12 m/s from 30 deg to port of the bow, turbulence off: the air less the
// ship's velocity is 12 m/s from there in the ship's frame for any heading, and before the
// ship's first sample it is the same in E.
TEST(WindOverDeck, AWindOverTheDeckBlowsFromTheShipsBowWhateverItsHeading) {
  namespace core = shipland::core;
  core::QuadrotorParams q;
  core::QuadrotorPlant plant(q, core::QuadrotorDisturbanceParams{}, 1, 1);
  core::WindParams w;
  w.speed_mps = 12.0;
  w.from_rad = 30.0 * M_PI / 180.0;
  w.intensity = 0.0;
  w.over_deck = true;
  plant.SetAir(w, core::DragParams{}, 0.001);
  plant.Reset(core::QuadrotorState{});
  const core::Vec3 p(1.0, 2.0, 3.0);
  core::Vec3 air = plant.AirVelocityE(0.0, p);
  EXPECT_NEAR(air.x(), -12.0 * std::cos(w.from_rad), 1e-12);
  EXPECT_NEAR(air.y(), -12.0 * std::sin(w.from_rad), 1e-12);
  for (const double heading : {0.0, 1.0, -2.5}) {
    core::DeckTrack ship;
    ship.psi2_rad = heading;
    ship.u2_mps = 5.0;
    ship.v2_mps = 0.5;
    plant.SetShip(ship);
    air = plant.AirVelocityE(0.0, p);
    const double c = std::cos(heading), s = std::sin(heading);
    const core::Vec3 ship_v(c * 5.0 - s * 0.5, s * 5.0 + c * 0.5, 0.0);
    const core::Vec3 rel = air - ship_v;
    // In the ship's frame: along the bow and to port.
    const double fwd = c * rel.x() + s * rel.y(), port = -s * rel.x() + c * rel.y();
    EXPECT_NEAR(fwd, -12.0 * std::cos(w.from_rad), 1e-9) << heading;
    EXPECT_NEAR(port, -12.0 * std::sin(w.from_rad), 1e-9) << heading;
    EXPECT_NEAR(rel.z(), 0.0, 1e-12);
  }
}

// configs/sea_state_4_wind.yaml as shipped (10 m/s over the deck, turbulence, airwake, drag):
// seeds 1-3 land within the limits, and over each flight the loop's observer's error is under a
// third of the horizontal disturbance it observes (RMS over the airborne steps after 10 s).
TEST(WindOverDeck, TheShippedSeaState4InWindLandsWithItsDisturbanceObserved) {
  const std::string src = SHIPLAND_SOURCE_DIR;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    sim::Scenario s =
        shipland::config::LoadScenarioFile(src + "/configs/sea_state_4_wind.yaml").scenario;
    s.Reseed(seed);
    ASSERT_TRUE(s.wind.on && s.wind.params.over_deck && s.airwake.on && s.drag.on);
    sim::Simulator simulator(s);
    sim::SummaryOptions opt;
    opt.horizon_s = s.sim.horizon_s;
    sim::SummaryAccumulator acc(opt);
    for (;;) {
      acc.Add(simulator.record());
      if (simulator.Done() ||
          (simulator.touchdown() && simulator.record().t_s > simulator.touchdown()->t_s + 1.0)) {
        break;
      }
      simulator.Advance();
    }
    const sim::Summary::DisturbanceError e = acc.Result().disturbance_error;
    ASSERT_TRUE(simulator.touchdown().has_value()) << seed;
    std::printf(
        "seed %d: touchdown %.3f m/s, %.3f m off; horizontal disturbance RMS %.3f / %.3f m/s^2, "
        "observer error %.3f / %.3f\n",
        static_cast<int>(seed), simulator.touchdown()->sink_speed_mps,
        simulator.touchdown()->miss_distance_m, e.true_rms[4], e.true_rms[5], e.rms[4], e.rms[5]);
    EXPECT_TRUE(simulator.touchdown()->within_limits())
        << seed << ": " << simulator.touchdown()->outside;
    EXPECT_GT(e.true_rms[4], 0.2) << "the wind must push the vehicle";
    EXPECT_LT(e.rms[4], e.true_rms[4] / 3.0) << seed;
    EXPECT_LT(e.rms[5], e.true_rms[5] / 3.0) << seed;
  }
}

// The loop's observer alone (sim/over_deck.hpp, L6a), level and at hover thrust: a velocity that
// grows at 1.2 m/s^2 in x that nothing it knows explains is a disturbance of 1.2 m/s^2 (within
// 1 % five time constants on, and nothing in y); on the deck the estimate is held whatever the
// velocity does (the gear's friction is not taken off); a push beyond what the largest tilt
// answers is bounded to g tan(max_tilt).
TEST(WindOverDeck, TheLoopsObserverSeesAnUnexplainedAccelerationHoldsOnTheDeckAndIsBounded) {
  namespace core = shipland::core;
  sim::LandingSettings landing;
  landing.on = true;
  landing.horizontal.on = true;
  core::QuadrotorParams q;
  q.Kt_Ns_per_m.setZero();  // what the vehicle's own friction explains is then nothing
  sim::OverDeck loop(landing, q);
  const core::VesselState ship;
  core::QuadrotorState x;
  const double dt = 0.001, L = landing.horizontal.observer_gain_per_s;
  double t = 0.0;
  auto step = [&](double ax, bool on_deck) {
    loop.Update(t, x, ship, on_deck);
    loop.Applied(q.mass_kg * q.gravity_mps2);
    x.V_B_mps.x() += ax * dt;  // level: body x is E x
    t += dt;
  };
  const int five_tau = static_cast<int>(5.0 / L / dt);
  for (int i = 0; i < five_tau; ++i) step(1.2, false);
  EXPECT_NEAR(loop.disturbance_x(), 1.2, 0.012);
  EXPECT_NEAR(loop.disturbance_y(), 0.0, 1e-12);
  const double held = loop.disturbance_x();
  for (int i = 0; i < 2000; ++i) step(i % 2 ? 50.0 : -80.0, true);
  EXPECT_EQ(loop.disturbance_x(), held) << "on the deck the estimate is held";
  for (int i = 0; i < five_tau; ++i) step(20.0, false);
  const double a_max = q.gravity_mps2 * std::tan(landing.horizontal.max_tilt_rad);
  EXPECT_NEAR(std::hypot(loop.disturbance_x(), loop.disturbance_y()), a_max, 1e-9);
  landing.horizontal.observer_gain_per_s = 0.0;
  sim::OverDeck off(landing, q);
  off.Update(0.0, x, ship);
  off.Applied(20.0);
  x.V_B_mps.x() += 1.0;
  off.Update(dt, x, ship);
  EXPECT_EQ(off.disturbance_x(), 0.0) << "observer_gain_per_s 0: no observer";
}
