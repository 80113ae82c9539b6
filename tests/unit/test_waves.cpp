// The vessel in waves (core/waves.hpp): the sea it generates has its JONSWAP spectrum's
// significant height and peak period, the deck's rates are the derivatives of its motion, the
// response operators shape it as documented, and a seed is one sea.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "shipland/config/scenario_config.hpp"
#include "shipland/core/checks.hpp"
#include "shipland/core/deck_sensor.hpp"
#include "shipland/core/waves.hpp"
#include "shipland/sim/roles.hpp"

namespace core = shipland::core;
namespace sim = shipland::sim;

namespace {

constexpr double kPi = 3.14159265358979323846;

core::SeaParams SeaState4() {
  core::SeaParams p;
  p.Hs_m = 2.5;
  p.Tp_s = 9.0;
  p.seed = 11;
  return p;
}

// Samples of f over [0, T) every dt.
template <typename F>
std::vector<double> Sampled(F f, double T, double dt) {
  std::vector<double> x;
  for (double t = 0.0; t < T; t += dt) x.push_back(f(t));
  return x;
}

double Variance(const std::vector<double>& x) {
  double m = 0.0, v = 0.0;
  for (double s : x) m += s;
  m /= static_cast<double>(x.size());
  for (double s : x) v += (s - m) * (s - m);
  return v / static_cast<double>(x.size());
}

// The frequency (rad/s) where the spectrum of x peaks: Welch's estimate (Hann-windowed
// segments of 2 048 samples, averaged) on a 0.005 rad/s grid, smoothed over +-0.03 rad/s.
double PeakFrequency(const std::vector<double>& x, double dt) {
  constexpr std::size_t kSegment = 2048;
  std::vector<double> w, power;
  for (double f = 0.2; f < 2.0; f += 0.005) {
    double sum = 0.0;
    for (std::size_t start = 0; start + kSegment <= x.size(); start += kSegment / 2) {
      double re = 0.0, im = 0.0;
      for (std::size_t i = 0; i < kSegment; ++i) {
        const double hann = 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(i) / kSegment);
        const double th = f * dt * static_cast<double>(i);
        re += hann * x[start + i] * std::cos(th);
        im += hann * x[start + i] * std::sin(th);
      }
      sum += re * re + im * im;
    }
    w.push_back(f);
    power.push_back(sum);
  }
  double best = 0.0, best_w = 0.0;
  for (std::size_t i = 6; i + 6 < w.size(); ++i) {
    double s = 0.0;
    for (std::size_t j = i - 6; j <= i + 6; ++j) s += power[j];
    if (s > best) {
      best = s;
      best_w = w[i];
    }
  }
  return best_w;
}

}  // namespace

TEST(Waves, TheSeaHasItsSignificantHeightAndPeakPeriodOverALongRun) {
  for (const double Hs : {1.25, 2.5, 4.0}) {
    core::SeaParams p = SeaState4();
    p.Hs_m = Hs;
    const core::WaveDeck deck(p, core::ShipResponse{});
    EXPECT_NEAR(4.0 * std::sqrt(deck.ElevationVariance()), Hs, 1e-12);
    // Three hours, as a sea state is defined over.
    const auto eta = Sampled([&](double t) { return deck.Elevation(t); }, 3 * 3600.0, 0.25);
    EXPECT_NEAR(4.0 * std::sqrt(Variance(eta)), Hs, 0.03 * Hs) << "Hs " << Hs;
    const double Tp = 2.0 * kPi / PeakFrequency(eta, 0.25);
    EXPECT_NEAR(Tp, p.Tp_s, 0.05 * p.Tp_s) << "Hs " << Hs;
  }
}

TEST(Waves, TheSumFollowsTheJonswapShapeComponentByComponent) {
  const core::SeaParams p = SeaState4();
  const core::WaveDeck deck(p, core::ShipResponse{});
  const auto& c = deck.components();
  ASSERT_EQ(c.size(), 200u);
  // a_i^2 / 2 = alpha S(w_i) dw: one alpha for every component.
  const double alpha0 = c[50].a * c[50].a / core::JonswapShape(p, c[50].w);
  for (const auto& k : c) {
    EXPECT_NEAR(k.a * k.a / core::JonswapShape(p, k.w), alpha0, 1e-9 * alpha0);
  }
  // The peak enhancement: gamma^1 at wp against Pierson-Moskowitz.
  core::SeaParams pm = p;
  pm.gamma = 1.0;
  const double wp = 2.0 * kPi / p.Tp_s;
  EXPECT_NEAR(core::JonswapShape(p, wp) / core::JonswapShape(pm, wp), 3.3, 1e-12);
}

TEST(Waves, TheDeckRatesAndAccelerationAreTheDerivativesOfItsMotion) {
  core::SeaParams p = SeaState4();
  p.ship_speed_mps = 5.0;
  const core::WaveDeck deck(p, core::ShipResponse{});
  const double h = 1e-4;
  for (double t = 0.0; t < 60.0; t += 7.3) {
    const auto a = deck.At(t - h), b = deck.At(t + h), m = deck.At(t);
    EXPECT_NEAR((b.heave_m - a.heave_m) / (2 * h), m.heave_rate_mps, 1e-6);
    EXPECT_NEAR((b.heave_rate_mps - a.heave_rate_mps) / (2 * h), m.heave_acc_mps2, 1e-6);
    EXPECT_NEAR((b.roll_rad - a.roll_rad) / (2 * h), m.roll_rate_radps, 1e-7);
    EXPECT_NEAR((b.pitch_rad - a.pitch_rad) / (2 * h), m.pitch_rate_radps, 1e-7);
  }
}

TEST(Waves, TheResponseOperatorsShapeTheDeckAsDocumented) {
  core::SeaParams p = SeaState4();
  core::ShipResponse unit;
  unit.heave = {1e6, 0.0, 1.0};  // a deck that rides the wave
  const core::WaveDeck rider(p, unit);
  for (double t = 0.0; t < 100.0; t += 3.1) {
    EXPECT_NEAR(rider.At(t).heave_m, rider.Elevation(t), 1e-9);
  }
  // The heave variance is that of the elevation through |H(we)|^2.
  const core::ShipResponse ship;
  const core::WaveDeck deck(p, ship);
  double expected = 0.0;
  for (const auto& c : deck.components()) {
    const double r = c.we / ship.heave.wn_radps;
    const double H2 =
        1.0 / ((1 - r * r) * (1 - r * r) + 4 * ship.heave.zeta * ship.heave.zeta * r * r);
    expected += 0.5 * c.a * c.a * H2;
  }
  const auto z = Sampled([&](double t) { return deck.At(t).heave_m; }, 3 * 3600.0, 0.5);
  EXPECT_NEAR(Variance(z), expected, 0.03 * expected);
  // Head seas: no roll; beam seas: roll, and more pitch in head seas than in beam seas.
  p.heading_rad = kPi;
  const core::WaveDeck head(p, ship);
  p.heading_rad = kPi / 2;
  const core::WaveDeck beam(p, ship);
  double roll_head = 0, roll_beam = 0, pitch_head = 0, pitch_beam = 0;
  for (double t = 0.0; t < 1200.0; t += 0.5) {
    roll_head = std::max(roll_head, std::abs(head.At(t).roll_rad));
    roll_beam = std::max(roll_beam, std::abs(beam.At(t).roll_rad));
    pitch_head = std::max(pitch_head, std::abs(head.At(t).pitch_rad));
    pitch_beam = std::max(pitch_beam, std::abs(beam.At(t).pitch_rad));
  }
  EXPECT_LT(roll_head, 1e-12);
  EXPECT_GT(roll_beam, 0.01);
  EXPECT_LT(pitch_beam, 1e-12);
  EXPECT_GT(pitch_head, 0.01);
}

TEST(Waves, ForwardSpeedIntoTheWavesRaisesTheEncounterFrequency) {
  core::SeaParams p = SeaState4();
  p.heading_rad = kPi;
  p.ship_speed_mps = 5.0;
  const core::WaveDeck deck(p, core::ShipResponse{});
  for (const auto& c : deck.components()) {
    EXPECT_DOUBLE_EQ(c.we, c.w + c.w * c.w / p.g_mps2 * 5.0);
  }
  p.heading_rad = 0.0;  // following seas: the short waves are overtaken, met at |we|
  const core::WaveDeck following(p, core::ShipResponse{});
  for (const auto& c : following.components()) {
    EXPECT_NEAR(c.we, std::abs(c.w - c.w * c.w / p.g_mps2 * 5.0), 1e-12);
  }
  EXPECT_NEAR(4.0 * std::sqrt(Variance(Sampled([&](double t) { return following.Elevation(t); },
                                               3 * 3600.0, 0.5))),
              p.Hs_m, 0.05 * p.Hs_m);
}

TEST(Waves, OneSeedIsOneSea) {
  const core::WaveDeck a(SeaState4(), core::ShipResponse{});
  const core::WaveDeck b(SeaState4(), core::ShipResponse{});
  core::SeaParams other = SeaState4();
  other.seed = 12;
  const core::WaveDeck c(other, core::ShipResponse{});
  double differs = 0.0;
  for (double t = 0.0; t < 30.0; t += 0.01) {
    EXPECT_EQ(a.At(t).heave_m, b.At(t).heave_m);
    EXPECT_EQ(a.At(t).roll_rad, b.At(t).roll_rad);
    differs = std::max(differs, std::abs(a.At(t).heave_m - c.At(t).heave_m));
  }
  EXPECT_GT(differs, 0.1);
}

TEST(Waves, BadParametersAreRefusedByName) {
  auto refusal = [](core::SeaParams p) {
    try {
      core::WaveDeck d(p, core::ShipResponse{});
    } catch (const core::ParameterError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  core::SeaParams p = SeaState4();
  p.Hs_m = -1.0;
  EXPECT_NE(refusal(p).find("waves.hs_m"), std::string::npos) << refusal(p);
  p = SeaState4();
  p.Tp_s = 0.0;
  EXPECT_NE(refusal(p).find("waves.tp_s"), std::string::npos);
  p = SeaState4();
  p.gamma = 0.5;
  EXPECT_NE(refusal(p).find("waves.peak_enhancement"), std::string::npos);
  p = SeaState4();
  p.components = 0;
  EXPECT_NE(refusal(p).find("waves.components"), std::string::npos);
}

// The deck as a ship measures it (vessel.sensor, core/deck_sensor.hpp): configs/sea_state_4.yaml
// with and without its sensor, stepped side by side.
namespace {

struct SensorBench {
  shipland::config::ScenarioConfig on, off;
  explicit SensorBench(const std::function<void(core::DeckSensorParams&)>& edit = nullptr) {
    on = shipland::config::LoadScenarioFile(std::string(SHIPLAND_SOURCE_DIR) +
                                            "/configs/sea_state_4.yaml");
    if (edit) edit(on.scenario.sensor.params);
    off = on;
    off.scenario.sensor.on = false;
  }
};

}  // namespace

TEST(DeckSensor, TheAirSideGetsTheSampleTakenALatencyBeforeHeldForAPeriodWithItsNoise) {
  SensorBench b;
  ASSERT_TRUE(b.on.scenario.sensor.on);
  const core::DeckSensorParams& p = b.on.scenario.sensor.params;
  sim::VesselMotionRole measured(b.on.scenario), truth(b.off.scenario);
  const core::WaveDeck deck(b.on.scenario.waves.sea, b.on.scenario.waves.response);
  const double heave_sigma = core::HeaveNoiseRms(p, std::sqrt(deck.HeaveVariance()));
  std::vector<sim::VesselSample> truths;
  for (std::int64_t k = 0; k <= 3000; ++k) {
    const sim::VesselSample m = *measured.Output(k), t = *truth.Output(k);
    truths.push_back(t);
    // The truth it carries is the vessel as it was.
    const sim::VesselSample back = sim::TrueVessel(m);
    ASSERT_NEAR(back.state.z2_m, t.state.z2_m, 1e-12) << "step " << k;
    ASSERT_NEAR(back.deck.roll_rad, t.deck.roll_rad, 1e-12) << "step " << k;
    EXPECT_EQ(m.state.x2_m, t.state.x2_m) << "only the deck is measured";
    EXPECT_EQ(m.state.psi2_rad, t.state.psi2_rad);
    // 50 Hz and 50 ms: sample j = (k - 50) / 20, taken at step 20 j, plus its error.
    const std::int64_t j = std::max<std::int64_t>(k - 50, 0) / 20;
    const auto e = core::SampleError(p, heave_sigma, j);
    const sim::VesselSample& at = truths[static_cast<std::size_t>(20 * j)];
    ASSERT_NEAR(m.state.z2_m, at.state.z2_m + e.z2_m, 1e-12) << "step " << k;
    ASSERT_NEAR(m.kinematics.heave_acc_mps2, at.kinematics.heave_acc_mps2 + e.heave_acc_mps2,
                1e-12);
    ASSERT_NEAR(m.deck.pitch_rad, at.deck.pitch_rad + e.pitch_rad, 1e-12) << "step " << k;
    measured.Advance(k);
    truth.Advance(k);
  }
}

TEST(DeckSensor, ItsNoiseHasTheUnitsFiguresAndItsBiasIsAdded) {
  SensorBench b([](core::DeckSensorParams& p) {
    p.heave_bias_m = 0.03;
    p.roll_bias_rad = 0.002;
  });
  const core::DeckSensorParams& p = b.on.scenario.sensor.params;
  EXPECT_DOUBLE_EQ(p.rate_hz, 50.0);
  EXPECT_DOUBLE_EQ(p.latency_s, 0.05);
  EXPECT_NEAR(p.attitude_noise_rad, 0.05 * kPi / 180.0, 1e-15);
  // "5 cm or 5 % of the heave, whichever is larger": sea state 4's deck heaves 0.7 m RMS here
  // (5 cm applies), a deck of 2 m RMS gets 10 cm.
  const core::WaveDeck deck(b.on.scenario.waves.sea, b.on.scenario.waves.response);
  const double heave_rms = std::sqrt(deck.HeaveVariance());
  EXPECT_NEAR(heave_rms, 0.72, 0.05);
  EXPECT_DOUBLE_EQ(core::HeaveNoiseRms(p, heave_rms), 0.05);
  EXPECT_DOUBLE_EQ(core::HeaveNoiseRms(p, 2.0), 0.1);
  double sz = 0, szz = 0, sr = 0, srr = 0;
  const int n = 20000;
  for (int j = 0; j < n; ++j) {
    const auto e = core::SampleError(p, 0.1, j);
    sz += e.z2_m;
    szz += e.z2_m * e.z2_m;
    sr += e.roll_rad;
    srr += e.roll_rad * e.roll_rad;
  }
  const double mz = sz / n, mr = sr / n;
  EXPECT_NEAR(mz, 0.03, 0.003);
  EXPECT_NEAR(std::sqrt(szz / n - mz * mz), 0.1, 0.005);
  EXPECT_NEAR(mr, 0.002, 2e-5);
  EXPECT_NEAR(std::sqrt(srr / n - mr * mr), p.attitude_noise_rad, 0.05 * p.attitude_noise_rad);
  // A sample's error is a function of its index alone.
  EXPECT_EQ(core::SampleError(p, 0.1, 777).z2_m, core::SampleError(p, 0.1, 777).z2_m);
  core::DeckSensorParams q = p;
  q.seed += 1;
  EXPECT_NE(core::SampleError(p, 0.1, 777).z2_m, core::SampleError(q, 0.1, 777).z2_m);
}
