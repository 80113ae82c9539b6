// Figures of merit of one run, accumulated step by step from the trajectory.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>

#include "shipland/core/types.hpp"
#include "shipland/sim/simulator.hpp"

namespace shipland::sim {

struct SummaryOptions {
  double horizon_s = 60.0;
  double rms_window_s = 10.0;          // RMS of e1 over the last this many seconds
  double settle_band_m = 0.05;         // |z_e| threshold for the settling time
  double observer_transient_s = 10.0;  // max |D - D_hat| is taken after this time
};

struct Summary {
  core::Vec4 e1_final = core::Vec4::Zero();
  core::Vec4 e1_rms_window = core::Vec4::Zero();
  core::Vec4 e1_max_abs = core::Vec4::Zero();
  std::optional<double> z_settle_time_s;  // empty: |z_e| was outside the band at the end
  double saturated_fraction = 0.0;        // fraction of steps with any input clipped
  std::array<double, 4> saturated_fraction_per_input{};
  core::Vec4 observer_error_max_after_transient = core::Vec4::Zero();
  std::int64_t steps = 0;
  bool finite = true;  // false if any state became NaN or infinite
  // The first step with a NaN or infinite state, command or estimate (when finite is false).
  std::optional<std::int64_t> first_non_finite_step;
  double first_non_finite_t_s = 0.0;
  // landing.window: the deck forecast against the true deck at the time it was made for (RMS
  // over every forecast whose time came within the run); none without forecasts.
  struct ForecastError {
    std::int64_t count = 0;
    double horizon_s = 0.0;  // the newest forecast's
    double heave_rms_m = 0.0, heave_rate_rms_mps = 0.0, roll_rms_rad = 0.0, pitch_rms_rad = 0.0;
  };
  std::optional<ForecastError> forecast_error;
  // vessel.estimator: the deck the law used against the true deck at the same step, and the
  // deck as received against it, by core::DeckQuantity: RMS errors, and the estimate's mean
  // normalised error squared ((error / sd)^2: 1 for an estimator whose covariance is right).
  struct EstimateError {
    std::int64_t count = 0;
    core::DeckValues rms{}, received_rms{}, nees{};
  };
  std::optional<EstimateError> estimate_error;
  // The observers' estimates against the true disturbance, airborne steps after
  // observer_transient_s: RMS of the error and of the truth, over D's four channels (12) and
  // the horizontal loop's x and y (docs/modelling.md L6a; zero estimate without the loop).
  struct DisturbanceError {
    std::int64_t count = 0;
    std::array<double, 6> rms{}, true_rms{};
  };
  DisturbanceError disturbance_error;
  // landing: the descents begun and the wave-offs flown (the phase's changes into DESCEND and
  // into WAVE_OFF over the records).
  std::int64_t descents = 0, wave_offs = 0;
};

class SummaryAccumulator {
 public:
  explicit SummaryAccumulator(const SummaryOptions& options) : options_(options) {}
  void Add(const StepRecord& r);
  Summary Result() const;

 private:
  SummaryOptions options_;
  Summary s_;
  core::Vec4 sum_sq_ = core::Vec4::Zero();
  std::int64_t window_count_ = 0;
  std::int64_t saturated_steps_ = 0;
  std::array<std::int64_t, 4> saturated_per_input_{};
  struct Pending {
    double t_s;
    DeckForecast f;
  };
  std::deque<Pending> forecasts_;  // made, their time not yet come
  Summary::ForecastError fc_sum_sq_;
  void AddForecast(const StepRecord& r);
  void AddEstimate(const StepRecord& r);
  bool inside_band_ = false;
  LandingPhase last_phase_ = LandingPhase::kNone;
  Summary::EstimateError est_sum_{};      // sums, made RMS and means by Result
  Summary::DisturbanceError dist_sum_{};  // the same
  double entered_band_s_ = 0.0;
};

}  // namespace shipland::sim
