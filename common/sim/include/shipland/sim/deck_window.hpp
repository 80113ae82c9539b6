// The deck forecast a landing window is judged on (landing.window, docs/modelling.md L8): the
// deck's heave, heave rate, roll and pitch as the air side receives them, each forecast by its
// own core::DeckPredictor, and whether the forecast deck stays within landing.limits around a
// touchdown time. Part of the landing guidance (sim/landing.hpp), for `shipland sim` and the
// process alike.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "shipland/core/deck_predictor.hpp"
#include "shipland/core/vessel.hpp"
#include "shipland/sim/inline_text.hpp"
#include "shipland/sim/scenario.hpp"

namespace shipland::sim {

// The deck forecast for one instant (LandingStatus.forecast_*, trajectory.csv fc_*).
struct DeckForecast {
  bool valid = false;      // none before the predictors' first fit
  double horizon_s = 0.0;  // how far ahead of the step it was made at
  double heave_m = 0.0, heave_rate_mps = 0.0, roll_rad = 0.0, pitch_rad = 0.0;
};

class DeckWindow {
 public:
  // The scenario's landing.window, judged against its landing.limits; a deck sample is
  // vessel.sensor.latency_s old when it arrives (none without a sensor). Forecasts reach
  // max_horizon_s past the newest sample's arrival.
  DeckWindow(const Scenario& s, double max_horizon_s);
  // The same from the landing settings, the run's horizon and the sensor's latency (0: none).
  DeckWindow(const LandingSettings& landing, double run_horizon_s, double latency_s,
             double max_horizon_s);
  void Reset();
  // The deck as received at t_s (t_s not decreasing).
  void Add(double t_s, const core::VesselKinematics& v, const core::DeckAttitude& deck);
  bool ready() const { return !paths_[0].empty(); }
  // The forecast deck at t_s, made at now_s.
  DeckForecast At(double t_s, double now_s) const;
  // Where the forecast deck exceeds a limit times `share` within landing.window.spread_s of
  // t_s (the first such limit and instant), its magnitude taken `sigmas` standard errors
  // larger; none where it is within them all. Without a forecast yet, every limit is exceeded.
  struct Exceedance {
    const char* name = "";            // "deck_pitch_deg", or "no forecast yet"
    double value = 0.0, limit = 0.0;  // in the name's unit
    double at_s = 0.0;                // the instant
  };
  std::optional<Exceedance> Exceeded(double t_s, double share, double sigmas = 0.0) const;
  // "forecast deck_pitch_deg 1.62 > 1.2 at +2.5 s" (relative to now_s).
  static InlineText Describe(const Exceedance& e, double now_s);
  // The predictors and the forecast (sim/role_state.cpp); the settings are the constructor's.
  void Save(core::StateWriter& w) const;
  void Restore(core::StateReader& r);

 private:
  enum Channel { kHeave = 0, kHeaveRate = 1, kRoll = 2, kPitch = 3, kChannels = 4 };
  // The forecast of a channel at t_s (of `path`: paths_ or errors_).
  double ValueAt(const std::vector<double>& path, double t_s) const;
  void Refresh();

  LandingWindowSettings w_;
  TouchdownLimits limits_;
  double horizon_s_;  // the run's (a restored predictor's times are within it)
  double latency_s_ = 0.0;
  int path_steps_ = 0;
  std::vector<core::DeckPredictor> predictors_;
  std::array<std::vector<double>, kChannels> paths_;   // each channel's forecast from ...
  std::array<std::vector<double>, kChannels> errors_;  // ... and its standard error, ...
  double path_start_s_ = 0.0;                          // ... the newest sample's time
  std::int64_t samples_seen_ = 0;
};

}  // namespace shipland::sim
