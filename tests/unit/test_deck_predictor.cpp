// The deck-motion forecast (core/deck_predictor.hpp, docs/modelling.md L3): within 1.5 % on a
// sum of sinusoids; on a JONSWAP deck (the shipped log, and the wave vessel with its sensor's
// noise) better than holding the last value, with its errors printed per horizon.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "shipland/core/checks.hpp"
#include "shipland/core/deck_predictor.hpp"
#include "shipland/core/waves.hpp"

namespace core = shipland::core;

namespace {

constexpr double kPi = 3.14159265358979323846;

// RMS of forecast and of hold-the-last-value errors at horizon h over a signal sampled every
// dt (x[i] at i dt), forecasting from each of the samples in [from, to) every `every`.
struct Errors {
  double forecast = 0.0, hold = 0.0, signal = 0.0;
};
Errors ForecastErrors(const std::vector<double>& x, double dt, const core::DeckPredictorParams& p,
                      double h, std::size_t from, std::size_t to, std::size_t every) {
  core::DeckPredictor pred(p);
  Errors e;
  int n = 0;
  const std::size_t ahead = static_cast<std::size_t>(std::llround(h / dt));
  for (std::size_t i = 0; i + ahead < x.size() && i < to; ++i) {
    pred.Add(static_cast<double>(i) * dt, x[i]);
    if (i < from || (i - from) % every != 0) continue;
    const auto f = pred.Forecast(h + static_cast<double>(i) * dt - pred.last_sample_s());
    if (!f) continue;
    const double truth = x[i + ahead];
    e.forecast += (*f - truth) * (*f - truth);
    e.hold += (x[i] - truth) * (x[i] - truth);
    e.signal += truth * truth;
    ++n;
  }
  EXPECT_GT(n, 10);
  e.forecast = std::sqrt(e.forecast / n);
  e.hold = std::sqrt(e.hold / n);
  e.signal = std::sqrt(e.signal / n);
  return e;
}

}  // namespace

TEST(DeckPredictor, ASumOfSinusoidsIsForecastNearlyExactly) {
  const double dt = 0.02;  // 50 Hz, as the deck sensor gives it
  std::vector<double> x;
  for (int i = 0; i < 180 * 50; ++i) {
    const double t = i * dt;
    x.push_back(0.5 * std::sin(2 * kPi * t / 7.0) + 0.8 * std::cos(2 * kPi * t / 9.0 + 0.3) +
                0.3 * std::sin(2 * kPi * t / 12.0 + 1.0) + 0.1);
  }
  const core::DeckPredictorParams p;
  for (const double h : {2.0, 5.0, 8.0}) {
    const Errors e = ForecastErrors(x, dt, p, h, 70 * 50, 170 * 50, 37);
    std::printf(
        "sum of sinusoids, %.0f s ahead: forecast error RMS %.2e, holding %.3f, signal %.3f\n", h,
        e.forecast, e.hold, e.signal);
    EXPECT_LT(e.forecast, 0.015 * e.signal) << h << " s ahead";
  }
}

TEST(DeckPredictor, OnAJonswapDeckItBeatsHoldingTheLastValue) {
  // The shipped motion log (Hs 0.2 m, Tp 8 s, 50 Hz, 70 s): its heave column.
  std::ifstream in(std::string(SHIPLAND_SOURCE_DIR) + "/configs/vessel_jonswap_hs0.2_tp8.csv");
  ASSERT_TRUE(in);
  std::string line;
  std::getline(in, line);
  std::vector<double> heave;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string t, z;
    std::getline(s, t, ',');
    std::getline(s, z, ',');
    heave.push_back(std::stod(z));
  }
  ASSERT_GT(heave.size(), 3000u);
  core::DeckPredictorParams p;
  p.window_s = 30.0;
  for (const double h : {1.0, 2.0, 4.0}) {
    const Errors e = ForecastErrors(heave, 0.02, p, h, 30 * 50, 3500, 13);
    std::printf(
        "configs/vessel_jonswap_hs0.2_tp8.csv, %.0f s ahead: forecast error RMS %.4f m, "
        "holding %.4f m, heave %.4f m\n",
        h, e.forecast, e.hold, e.signal);
    EXPECT_LT(e.forecast, e.hold) << h << " s ahead";
  }
  // The wave vessel of sea state 4 through a 5 cm noise, over ten minutes.
  core::SeaParams sea;
  sea.Hs_m = 2.5;
  sea.Tp_s = 9.0;
  sea.ship_speed_mps = 5.0;
  const core::WaveDeck deck(sea, core::ShipResponse{});
  std::vector<double> z;
  std::uint64_t state = 12345;
  for (int i = 0; i < 600 * 50; ++i) {
    // A cheap, seeded uniform noise of 5 cm RMS (sqrt(3) * 5 cm half-width).
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5;
    z.push_back(deck.At(i * 0.02).heave_m + u * 2 * std::sqrt(3.0) * 0.05);
  }
  for (const double h : {2.0, 5.0, 8.0}) {
    const Errors e = ForecastErrors(z, 0.02, core::DeckPredictorParams{}, h, 60 * 50, 590 * 50, 11);
    std::printf(
        "sea state 4 deck with 5 cm noise, %.0f s ahead: forecast error RMS %.3f m, "
        "holding %.3f m, heave %.3f m\n",
        h, e.forecast, e.hold, e.signal);
    EXPECT_LT(e.forecast, e.hold) << h << " s ahead";
  }
}

TEST(DeckPredictor, BadParametersAreRefusedByName) {
  core::DeckPredictorParams p;
  p.order = 0;
  EXPECT_THROW(core::DeckPredictor{p}, core::ParameterError);
  p = core::DeckPredictorParams{};
  p.window_s = 5.0;  // 25 samples for an order of 20
  try {
    core::DeckPredictor d(p);
    FAIL() << "accepted";
  } catch (const core::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("predictor.window_s"), std::string::npos) << e.what();
  }
  const core::DeckPredictor d{core::DeckPredictorParams{}};
  EXPECT_FALSE(d.Forecast(1.0)) << "no forecast before a fit";
}

// A deck in calm water (a constant) is forecast as that constant, with no error, and the
// first fit comes at first_fit_s rather than when the whole window has filled.
TEST(DeckPredictor, ACalmDeckIsForecastConstantFromTheFirstFit) {
  core::DeckPredictorParams p;
  p.first_fit_s = 20.0;
  core::DeckPredictor pred(p);
  double t = 0.0;
  for (; t < 19.5; t += 0.02) pred.Add(t, 0.25);
  EXPECT_FALSE(pred.ready()) << "at " << t << " s";
  for (; t < 20.1; t += 0.02) pred.Add(t, 0.25);
  ASSERT_TRUE(pred.ready());
  EXPECT_DOUBLE_EQ(*pred.Forecast(3.0), 0.25);
  const std::vector<double> err = pred.PathError(10);
  ASSERT_EQ(err.size(), 11u);
  EXPECT_DOUBLE_EQ(err.back(), 0.0);
}

// The forecast's standard error (PathError) is what the forecast errs by: on a noisy sea-state-4
// heave, the RMS of the error over many forecasts is within a third of the mean predicted
// standard error at 1, 2.5 and 4 s, and both grow with the horizon.
TEST(DeckPredictor, ItsStandardErrorIsTheErrorItMakes) {
  core::SeaParams sea;
  sea.Hs_m = 2.5;
  sea.Tp_s = 9.0;
  const core::WaveDeck deck(sea, core::ShipResponse{});
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.05);
  const double dt = 0.02;
  std::vector<double> x;
  for (int i = 0; i < 400 * 50; ++i) x.push_back(deck.At(i * dt).heave_m + noise(rng));
  const core::DeckPredictorParams p;
  double last_rms = 0.0;
  for (const double h : {1.0, 2.5, 4.0}) {
    core::DeckPredictor pred(p);
    const auto ahead = static_cast<std::size_t>(std::llround(h / dt));
    double sq = 0.0, se = 0.0;
    int n = 0;
    for (std::size_t i = 0; i + ahead < x.size(); ++i) {
      pred.Add(static_cast<double>(i) * dt, x[i]);
      if (i < 70 * 50 || i % 53 != 0) continue;
      const double u = h + static_cast<double>(i) * dt - pred.last_sample_s();
      const int steps = static_cast<int>(std::ceil(u / p.sample_dt_s));
      const double err = *pred.Forecast(u) - deck.At(static_cast<double>(i + ahead) * dt).heave_m;
      sq += err * err;
      se += pred.PathError(steps).back();
      ++n;
    }
    const double rms = std::sqrt(sq / n), predicted = se / n;
    std::printf(
        "sea state 4 heave, %.1f s ahead: error RMS %.3f m, predicted standard error %.3f m\n", h,
        rms, predicted);
    EXPECT_NEAR(predicted, rms, rms / 3.0) << h << " s ahead";
    EXPECT_GT(rms, last_rms);
    last_rms = rms;
  }
}
