#include "shipland/sim/deck_window.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace shipland::sim {

namespace {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
}

DeckWindow::DeckWindow(const Scenario& s, double max_horizon_s)
    : DeckWindow(s.landing, s.sim.horizon_s, s.sensor.on ? s.sensor.params.latency_s : 0.0,
                 max_horizon_s) {}

DeckWindow::DeckWindow(const LandingSettings& landing, double run_horizon_s, double latency_s,
                       double max_horizon_s)
    : w_(landing.window),
      limits_(landing.limits),
      horizon_s_(run_horizon_s),
      latency_s_(latency_s) {
  const double dt = w_.predictor.sample_dt_s;
  // From the newest sample to the end of the furthest spread, a sample period late at most.
  path_steps_ =
      static_cast<int>(std::ceil((max_horizon_s + latency_s_ + w_.spread_s + dt) / dt)) + 1;
  Reset();
}

void DeckWindow::Reset() {
  predictors_.assign(kChannels, core::DeckPredictor(w_.predictor));
  // Room for every forecast, so that a refresh in the step allocates nothing.
  for (auto& p : predictors_) p.Reserve(path_steps_);
  for (auto& p : paths_) {
    p.clear();
    p.reserve(static_cast<std::size_t>(path_steps_) + 1);
  }
  for (auto& p : errors_) {
    p.clear();
    p.reserve(static_cast<std::size_t>(path_steps_) + 1);
  }
  path_start_s_ = 0.0;
  samples_seen_ = 0;
}

void DeckWindow::Add(double t_s, const core::VesselKinematics& v, const core::DeckAttitude& deck) {
  predictors_[kHeave].Add(t_s, v.z2_m);
  predictors_[kHeaveRate].Add(t_s, v.w2_mps);
  predictors_[kRoll].Add(t_s, deck.roll_rad);
  predictors_[kPitch].Add(t_s, deck.pitch_rad);
  if (predictors_[0].samples() != samples_seen_) Refresh();
}

void DeckWindow::Refresh() {
  samples_seen_ = predictors_[0].samples();
  path_start_s_ = predictors_[0].last_sample_s();
  for (int c = 0; c < kChannels; ++c) {
    predictors_[c].Path(path_steps_, paths_[c]);
    predictors_[c].PathError(path_steps_, errors_[c]);
  }
  // A channel without a fit (not finite) leaves the window without a forecast.
  for (const auto& p : paths_) {
    if (p.empty()) {
      for (auto& q : paths_) q.clear();
      return;
    }
  }
}

double DeckWindow::ValueAt(const std::vector<double>& y, double t_s) const {
  // The deck at t_s is the stream at t_s + latency; the past is the newest sample.
  const double u = std::clamp((t_s + latency_s_ - path_start_s_) / w_.predictor.sample_dt_s, 0.0,
                              static_cast<double>(y.size() - 1));
  const auto lo = static_cast<std::size_t>(std::floor(u));
  const std::size_t hi = std::min(lo + 1, y.size() - 1);
  return y[lo] + (u - static_cast<double>(lo)) * (y[hi] - y[lo]);
}

DeckForecast DeckWindow::At(double t_s, double now_s) const {
  DeckForecast f;
  if (!ready()) return f;
  f.valid = true;
  f.horizon_s = t_s - now_s;
  f.heave_m = ValueAt(paths_[kHeave], t_s);
  f.heave_rate_mps = ValueAt(paths_[kHeaveRate], t_s);
  f.roll_rad = ValueAt(paths_[kRoll], t_s);
  f.pitch_rad = ValueAt(paths_[kPitch], t_s);
  return f;
}

std::optional<DeckWindow::Exceedance> DeckWindow::Exceeded(double t_s, double share,
                                                           double sigmas) const {
  if (!ready()) return Exceedance{"no forecast yet", 0.0, 0.0, t_s};
  struct Limit {
    int channel;
    const char* name;
    double limit, unit;
  };
  const Limit checks[] = {{kHeaveRate, "deck_heave_rate_mps", limits_.deck_heave_rate_mps, 1.0},
                          {kRoll, "deck_roll_deg", limits_.deck_roll_rad, kRadToDeg},
                          {kPitch, "deck_pitch_deg", limits_.deck_pitch_rad, kRadToDeg}};
  // The spread's two ends, then every model step between them.
  const double dt = w_.predictor.sample_dt_s, lo = t_s - w_.spread_s, hi = t_s + w_.spread_s;
  const double first_step =
      path_start_s_ - latency_s_ + dt * std::ceil((lo + latency_s_ - path_start_s_) / dt);
  for (const Limit& l : checks) {
    auto exceeds = [&](double t) -> std::optional<Exceedance> {
      double v = std::abs(ValueAt(paths_[l.channel], t));
      if (sigmas > 0.0) v += sigmas * ValueAt(errors_[l.channel], t);
      if (v <= share * l.limit) return std::nullopt;
      return Exceedance{l.name, v * l.unit, share * l.limit * l.unit, t};
    };
    if (auto e = exceeds(lo)) return e;
    if (auto e = exceeds(hi)) return e;
    for (double t = first_step; t < hi; t += dt) {
      if (auto e = exceeds(t)) return e;
    }
  }
  return std::nullopt;
}

InlineText DeckWindow::Describe(const Exceedance& e, double now_s) {
  if (e.limit == 0.0) return e.name;
  char b[160];
  std::snprintf(b, sizeof(b), "forecast %s %.3g > %.3g at %+.2f s", e.name, e.value, e.limit,
                e.at_s - now_s);
  return b;
}

}  // namespace shipland::sim
