// The landing window (landing.window, sim/deck_window.hpp, docs/modelling.md L8): the descent
// waits at the final height for a deck the forecast says will be within the limits at
// touchdown, a forecast that turns before touchdown is a wave-off, and the landing comes at the
// next window; a window the file gets wrong is refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "shipland/config/scenario_config.hpp"
#include "shipland/sim/landing.hpp"
#include "shipland/sim/outcome.hpp"
#include "text_fixture.hpp"

namespace core = shipland::core;
namespace sim = shipland::sim;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// configs/sea_state_4.yaml with its landing replaced by `landing` (a YAML flow mapping's body).
shipland::config::ScenarioConfig WithLanding(const std::string& landing) {
  const std::string src = SHIPLAND_SOURCE_DIR;
  std::string text = shipland::testing::ReadText(src + "/configs/sea_state_4.yaml");
  text = text.substr(0, text.find("\nlanding:") + 1);
  text += "landing: {" + landing + "}\n";
  return shipland::config::LoadScenarioText(text, "window.yaml");
}

std::string Refusal(const std::string& landing) {
  try {
    WithLanding(landing);
  } catch (const shipland::config::ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

// A constructed deck: pitch 2 deg (beyond the 1.5 deg limit) at a 10 s period, so that it is
// within the window's 0.8 x 1.5 deg only about its zero crossings; roll and heave rate small.
// `list_deg` is added to the pitch (the ship heels: nothing a forecast foresees).
struct Deck {
  double list_deg = 0.0;
  double pitch(double t) const { return (2.0 * std::sin(2.0 * M_PI * t / 10.0) + list_deg) * kDeg; }
  core::DeckAttitude At(double t) const {
    core::DeckAttitude d;
    d.roll_rad = 0.5 * kDeg * std::sin(2.0 * M_PI * t / 7.0);
    d.pitch_rad = pitch(t);
    return d;
  }
  core::VesselKinematics Heave(double t) const {
    core::VesselKinematics v;
    v.z2_m = 0.3 * std::sin(2.0 * M_PI * t / 9.0);
    v.w2_mps = 0.3 * 2.0 * M_PI / 9.0 * std::cos(2.0 * M_PI * t / 9.0);
    return v;
  }
};

}  // namespace

TEST(Window, ItWaitsForACalmDeckWavesOffWhenTheForecastTurnsAndLandsAtTheNextWindow) {
  auto cfg = WithLanding(
      "hold_height_m: 3.0, descent_start_s: 2.0, retry_after_s: 2.0, "
      "window: {predictor: {first_fit_s: 20}}");
  sim::Scenario& s = cfg.scenario;
  s.sensor.on = false;  // the constructed deck is what the air side receives
  sim::LandingGuidance g(s);
  using P = sim::LandingPhase;
  const double dt = s.sim.control_dt_s, limit = s.landing.limits.deck_pitch_rad;
  Deck deck;
  double t = 0.0;
  std::optional<sim::PhaseTransition> last;
  auto step = [&](bool on_deck = false) {
    t += dt;
    g.AddDeck(t, deck.Heave(t), deck.At(t));
    if (auto tr = g.Update(t, sim::FlightMode::kTracking, on_deck, g.ReferenceAt(t).z)) last = tr;
  };
  auto run_until = [&](P phase, double limit_s) {
    while (g.phase() != phase && t < limit_s) step();
    return g.phase() == phase;
  };
  ASSERT_TRUE(run_until(P::kDescend, 10.0));
  // Down to the final height, and resting there while there is no forecast (the first fit at
  // 20 s), the reference continuous with its derivatives.
  while (t < 19.0) {
    const double h = 1e-5;
    const auto a = g.ReferenceAt(t - h), b = g.ReferenceAt(t + h), m = g.ReferenceAt(t);
    EXPECT_NEAR((b.z - a.z) / (2 * h), m.z_dot, 1e-6) << t;
    EXPECT_LE(std::abs(m.z_dot), s.landing.descent.descent_speed_mps + 1e-9);
    EXPECT_LE(std::abs(m.z_ddot), s.landing.descent.max_accel_mps2 + 1e-9);
    step();
    ASSERT_EQ(g.phase(), P::kDescend) << "no final descent without a forecast, t = " << t;
  }
  EXPECT_NEAR(g.ReferenceAt(t).z, s.landing.final_height_m, 1e-9);
  EXPECT_NEAR(g.ReferenceAt(t).z_dot, 0.0, 1e-12);

  // The first window: the deck the forecast saw is within 0.8 of the limit at touchdown.
  ASSERT_TRUE(run_until(P::kFinal, 60.0));
  EXPECT_GE(t, 20.0);
  const double touchdown = t + g.final_duration_s();
  for (double u = touchdown - 0.5; u <= touchdown + 0.5; u += 0.05) {
    EXPECT_LE(std::abs(deck.pitch(u)), 0.85 * limit) << "the deck at " << u - t << " s";
  }
  const sim::DeckForecast f = g.TouchdownForecast(t);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.pitch_rad, deck.pitch(t + f.horizon_s), 0.05 * kDeg) << "a sinusoid forecast";
  EXPECT_NEAR(f.heave_m, deck.Heave(t + f.horizon_s).z2_m, 0.01);

  // The ship heels by 3 deg a moment into the final descent: the forecast leaves the limits,
  // the landing is waved off, climbing back to the hold.
  const double heel = t + 0.3;
  while (t < heel) step();
  deck.list_deg = 3.0;
  ASSERT_TRUE(run_until(P::kWaveOff, touchdown - s.landing.window.commit_s));
  ASSERT_TRUE(last.has_value());
  EXPECT_NE(last->cause.find("landing.window: forecast deck_pitch_deg"), std::string::npos)
      << last->cause;
  EXPECT_EQ(g.wave_offs(), 1);
  const double heeled_until = t + 1.0;
  while (t < heeled_until) step();
  deck.list_deg = 0.0;

  // Back at the hold, the next descent, the next window; the gear meets the deck at the
  // touchdown time: a landing within the limit.
  ASSERT_TRUE(run_until(P::kHold, t + 20.0));
  ASSERT_TRUE(run_until(P::kDescend, t + 10.0));
  EXPECT_EQ(g.descents(), 2);
  ASSERT_TRUE(run_until(P::kFinal, t + 60.0));
  const double second = t + g.final_duration_s();
  while (t < second) step();
  EXPECT_NEAR(g.ReferenceAt(t).z, s.landing.descent.touchdown_height_m, 0.01);
  step(true);
  EXPECT_EQ(g.phase(), P::kTouchdown);
  EXPECT_LE(std::abs(deck.pitch(t)), limit);
  EXPECT_EQ(g.wave_offs(), 1);
}

// The deck forecast a window is judged on, end to end through `shipland sim`'s role logic: on
// seeds of the shipped sea-state-4 scenario with the window, every touchdown is within the
// deck's limits, and the forecast's error is recorded.
TEST(Window, EveryWindowedTouchdownOnASeaState4DeckIsWithinTheDeckLimits) {
  auto cfg = WithLanding("hold_height_m: 3.0, descent_start_s: 20.0, horizontal: {}, window: {}");
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    sim::Scenario s = cfg.scenario;
    s.Reseed(seed);
    const sim::LandingOutcome o = sim::FlyLanding(s);
    SCOPED_TRACE("seed " + std::to_string(seed));
    if (o.touchdown) {
      EXPECT_LE(std::abs(o.touchdown->deck_pitch_rad), s.landing.limits.deck_pitch_rad);
      EXPECT_LE(std::abs(o.touchdown->deck_roll_rad), s.landing.limits.deck_roll_rad);
      EXPECT_LE(std::abs(o.touchdown->deck_heave_rate_mps), s.landing.limits.deck_heave_rate_mps);
    }
  }
}

TEST(Window, AWindowTheFileGetsWrongIsRefusedByName) {
  const struct {
    const char* landing;
    const char* says;
  } cases[] = {
      {"hold_height_m: 3.0, final_height_m: 0.25, window: {}", "landing.final_height_m"},
      {"hold_height_m: 3.0, final_height_m: 0.25, window: {}", "at least"},
      {"hold_height_m: 3.0, final_height_m: 3.5, window: {}", "below hold_height_m"},
      {"window: {margin: 1.5}", "landing.window.margin"},
      {"window: {predictor: {order: 2.5}}", "landing.window.predictor.order"},
      {"window: {predictor: {window_s: 20, first_fit_s: 30}}",
       "landing.window.predictor.first_fit_s"},
      {"window: {predictor: {sample_dt_s: 1.0e-6}}", "landing.window.predictor.sample_dt_s"},
      {"window: {predictor: {sample_dt_s: 0.001, window_s: 1000}}", "at most 100000 samples"},
      {"window: {predictorr: {}}", "predictorr"},
  };
  for (const auto& c : cases) {
    const std::string e = Refusal(c.landing);
    EXPECT_NE(e.find("window.yaml:"), std::string::npos) << c.landing << ": " << e;
    EXPECT_NE(e.find(c.says), std::string::npos) << c.landing << ": " << e;
  }
}
