// The deck estimator (core/deck_estimator.hpp) on a known signal: a sum of sinusoids around a
// ship's encounter frequency with a mean offset, sampled at 50 Hz with a motion sensor's white
// noise and delivered 50 ms late. Its errors must be what its own covariance says they are: the
// normalised estimation error squared, averaged over independent runs, within the chi-square
// bounds of that many runs; and far below the raw samples' error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "shipland/core/deck_estimator.hpp"

namespace shipland::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// A channel's motion: sum of sinusoids a_i sin(w_i t + p_i) plus a mean.
struct Signal {
  double mean = 0.0;
  std::vector<double> a, w, p;
  double At(double t) const {
    double v = mean;
    for (std::size_t i = 0; i < a.size(); ++i) v += a[i] * std::sin(w[i] * t + p[i]);
    return v;
  }
  double Rate(double t) const {
    double v = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) v += a[i] * w[i] * std::cos(w[i] * t + p[i]);
    return v;
  }
  double Acc(double t) const {
    double v = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) v -= a[i] * w[i] * w[i] * std::sin(w[i] * t + p[i]);
    return v;
  }
};

// The stationary spectrum of the estimator's own model at w0 (damping z, forcing twice
// low-passed at w0), up to a constant: S(w) = 1 / ((w^2 + w0^2)^2 |w0^2 - w^2 + 2 i z w0 w|^2).
double ModelSpectrum(double w, double w0, double z) {
  const double re = w0 * w0 - w * w, im = 2.0 * z * w0 * w;
  return 1.0 / ((w * w + w0 * w0) * (w * w + w0 * w0) * (re * re + im * im));
}

// A channel of the given RMS: n components at log-spaced frequencies from 0.05 to 8 rad/s, each
// of amplitude sqrt(2 S(w) dw) (scaled to the RMS) and random phase: a Gaussian process of
// that spectrum as n grows, every moment of it there in each run.
template <typename Spectrum>
Signal MakeSignal(std::mt19937_64& g, double rms, double mean, int n, Spectrum spectrum) {
  Signal s;
  s.mean = mean;
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
  const double lo = 0.05, hi = 8.0, r = std::pow(hi / lo, 1.0 / n);
  double power = 0.0;
  for (int i = 0; i < n; ++i) {
    const double w = lo * std::pow(r, i + 0.5), dw = lo * std::pow(r, i) * (r - 1.0);
    s.w.push_back(w);
    s.a.push_back(std::sqrt(2.0 * spectrum(w) * dw));
    s.p.push_back(phase(g));
    power += 0.5 * s.a.back() * s.a.back();
  }
  for (double& a : s.a) a *= rms / std::sqrt(power);
  return s;
}

struct Flight {
  // Per evaluation time: the normalised error squared of each of the seven quantities.
  std::vector<DeckValues> nees;
  DeckValues sq_error{}, sq_raw_error{};  // summed over evaluations
  int evaluations = 0;
};

enum class Sea { kModel, kNarrow };

// One run of horizon_s: samples at 50 Hz, each delivered p.latency_s late and held; the
// estimate compared with the truth every 0.1 s after the adaptation's first two windows.
Flight Fly(std::uint64_t seed, double horizon_s, const DeckEstimatorParams& p, Sea sea) {
  std::mt19937_64 g(seed);
  const double w0 = 0.9;
  auto model = [&](double w) { return ModelSpectrum(w, w0, p.damping); };
  // A narrow sea: a Gaussian peak of 10 % width about w0 (a long-crested swell).
  auto narrow = [&](double w) { return std::exp(-0.5 * std::pow((w - w0) / (0.1 * w0), 2)); };
  auto make = [&](double rms, double mean) {
    return sea == Sea::kModel ? MakeSignal(g, rms, mean, 160, model)
                              : MakeSignal(g, rms, mean, 160, narrow);
  };
  const Signal heave = make(0.6, 0.3);
  const Signal roll = make(1.0 * kDeg, 0.5 * kDeg);
  const Signal pitch = make(0.7 * kDeg, -0.2 * kDeg);
  std::normal_distribution<double> n(0.0, 1.0);
  DeckEstimator est(p);
  const std::int64_t period = 20, latency = est.latency_steps();  // 50 Hz at 1 ms
  const auto steps = static_cast<std::int64_t>(horizon_s / p.step_s);
  Flight run;
  DeckValues raw{};
  for (std::int64_t k = 0; k < steps; ++k) {
    const std::int64_t taken = k - latency;
    if (taken >= 0 && taken % period == 0) {
      const double t = static_cast<double>(taken) * p.step_s;
      raw = {heave.At(t) + p.heave_noise_m * n(g),
             heave.Rate(t) + p.heave_rate_noise_mps * n(g),
             heave.Acc(t) + p.heave_acc_noise_mps2 * n(g),
             roll.At(t) + p.attitude_noise_rad * n(g),
             pitch.At(t) + p.attitude_noise_rad * n(g),
             roll.Rate(t) + p.attitude_rate_noise_radps * n(g),
             pitch.Rate(t) + p.attitude_rate_noise_radps * n(g)};
      est.Add(taken, raw);
    }
    const double t = static_cast<double>(k) * p.step_s;
    if (!est.ready() || k % 100 != 0 || t < 2.0 * p.adapt_window_s) continue;
    const DeckValues truth = {heave.At(t), heave.Rate(t), heave.Acc(t), roll.At(t),
                              pitch.At(t), roll.Rate(t),  pitch.Rate(t)};
    const DeckEstimate e = est.At(k);
    DeckValues v{};
    for (int i = 0; i < 7; ++i) {
      const double err = e.value[i] - truth[i];
      v[i] = err * err / (e.sd[i] * e.sd[i]);
      run.sq_error[i] += err * err;
      run.sq_raw_error[i] += (raw[i] - truth[i]) * (raw[i] - truth[i]);
    }
    run.nees.push_back(v);
    ++run.evaluations;
  }
  return run;
}

const char* const kNames[7] = {"heave", "heave rate", "heave acc", "roll",
                               "pitch", "roll rate",  "pitch rate"};

struct Consistency {
  double anees = 0.0;   // the average over runs and times
  double inside = 0.0;  // the share of times whose average over runs is within the bounds
  double above = 0.0;   // ... above the upper bound
  double rms = 0.0, raw_rms = 0.0;
};

// Over `runs` runs: per time, the NEES averaged over the runs against chi-square(runs) / runs's
// two-sided 95 % bounds.
Consistency Check(const std::vector<Flight>& all, int i, double lower, double upper) {
  Consistency c;
  const auto runs = static_cast<double>(all.size());
  const std::size_t times = all[0].nees.size();
  for (std::size_t t = 0; t < times; ++t) {
    double anees = 0.0;
    for (const Flight& r : all) anees += r.nees[t][i];
    anees /= runs;
    c.anees += anees / static_cast<double>(times);
    if (anees >= lower && anees <= upper) c.inside += 1.0 / static_cast<double>(times);
    if (anees > upper) c.above += 1.0 / static_cast<double>(times);
  }
  for (const Flight& r : all) {
    c.rms += r.sq_error[i] / r.evaluations / runs;
    c.raw_rms += r.sq_raw_error[i] / r.evaluations / runs;
  }
  c.rms = std::sqrt(c.rms);
  c.raw_rms = std::sqrt(c.raw_rms);
  std::printf(
      "%-10s ANEES %.3f, within the bounds %.1f %% of times (above %.1f %%), RMS error "
      "%.4g (the samples as received: %.4g)\n",
      kNames[i], c.anees, 100.0 * c.inside, 100.0 * c.above, c.rms, c.raw_rms);
  return c;
}

// chi-square(16) two-sided 95 %: [6.91, 28.85].
constexpr int kRuns = 16;
constexpr double kLower = 6.91 / kRuns, kUpper = 28.85 / kRuns;

// On a sea of the model's own spectrum the filter is consistent: its errors are as large as
// its covariance says, neither larger nor smaller, at 90 % of times or more (95 % would be
// the bounds' own rate; the adaptation's estimate of the spectrum takes some of it).
TEST(DeckEstimator, ConsistentOnItsModelsSea) {
  DeckEstimatorParams p;
  p.period_s = 2 * kPi / 0.9;
  std::vector<Flight> all;
  for (int r = 0; r < kRuns; ++r) all.push_back(Fly(100 + r, 300.0, p, Sea::kModel));
  for (int i = 0; i < 7; ++i) {
    const Consistency c = Check(all, i, kLower, kUpper);
    EXPECT_GE(c.inside, 0.9) << kNames[i];
    EXPECT_GT(c.anees, 0.75) << kNames[i];
    EXPECT_LT(c.anees, 1.3) << kNames[i];
    EXPECT_LT(c.rms, 0.8 * c.raw_rms) << kNames[i];
  }
}

// On a narrow swell the model is wider than the sea: the errors stay within the covariance
// (the estimator never claims more than it knows) and far below the samples' own.
TEST(DeckEstimator, NeverOverconfidentOnANarrowSwell) {
  DeckEstimatorParams p;
  std::vector<Flight> all;
  for (int r = 0; r < kRuns; ++r) all.push_back(Fly(200 + r, 300.0, p, Sea::kNarrow));
  for (int i = 0; i < 7; ++i) {
    const Consistency c = Check(all, i, kLower, kUpper);
    EXPECT_LT(c.above, 0.05) << kNames[i];
    EXPECT_LT(c.anees, 1.0) << kNames[i];
    EXPECT_LT(c.rms, 0.8 * c.raw_rms) << kNames[i];
  }
}

}  // namespace
}  // namespace shipland::core
