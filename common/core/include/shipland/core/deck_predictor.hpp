// A deck-motion forecast from the vessel stream alone (docs/modelling.md L3): one signal (heave,
// roll or pitch as the air side receives it) resampled every sample_dt_s, an autoregressive
// model of order p fitted by ridge-regularised least squares over the last window_s and refitted
// every refit_every_s, and the forecast by running the model forward from the newest samples.
// Everything a sample, a fit and a forecast need is allocated at construction (and by Reserve),
// so that the control step that feeds it allocates nothing.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "shipland/core/state_io.hpp"

namespace shipland::core {

struct DeckPredictorParams {
  double sample_dt_s = 0.2;    // the model's step (a deck's motion has little above 2 rad/s)
  int order = 20;              // p: 4 s of history at 0.2 s
  double window_s = 60.0;      // the fit's history
  double refit_every_s = 1.0;  // a new fit this often
  double ridge = 1e-12;        // times the trace of the normal matrix / p
  double first_fit_s = 0.0;    // the first fit once this much is there (0: the whole window)
};

class DeckPredictor {
 public:
  // Throws ParameterError for a step, window or refit period that is not > 0, an order below 1
  // or a window shorter than 3 orders of samples.
  explicit DeckPredictor(const DeckPredictorParams& p);

  // The signal's value at t_s (t_s not decreasing): the model samples the newest value at each
  // multiple of sample_dt_s it passes.
  void Add(double t_s, double value);
  // A fit is there (first_fit_s of the signal, or the window, has come once).
  bool ready() const { return fitted_; }
  // Room for forecasts of up to `steps` model steps: Path and PathError of as many steps then
  // allocate nothing (into vectors that hold steps + 1 values).
  void Reserve(int steps);
  // The forecast at the newest sample's time plus horizon_s (0 <= horizon_s), linear between the
  // model's steps; nothing before the first fit.
  std::optional<double> Forecast(double horizon_s) const;
  // The forecast at the newest sample's time plus j sample_dt_s, for j = 0 .. steps (j = 0: the
  // newest sample itself), into path; empty before the first fit.
  void Path(int steps, std::vector<double>& path) const;
  std::vector<double> Path(int steps) const;
  // The standard error of Path(steps)'s forecasts, from the fit's residual variance s^2 and the
  // model's impulse response psi: s sqrt(sum_{i<j} psi_i^2) at step j (0 at j = 0), into error;
  // empty before the first fit.
  void PathError(int steps, std::vector<double>& error) const;
  std::vector<double> PathError(int steps) const;
  // How many samples the model has taken (a new forecast follows each).
  std::int64_t samples() const { return samples_; }
  // The time of the newest sample the forecast starts from.
  double last_sample_s() const { return last_sample_s_; }
  const DeckPredictorParams& params() const { return p_; }
  // The time the model samples next (Add samples every step it passes up to its t_s).
  double next_sample_s() const { return next_sample_s_; }
  // The history and the fit (core/state_io.hpp); the parameters are the constructor's.
  void Save(StateWriter& w) const;
  void Restore(StateReader& r);

 private:
  void Refit();
  // The i-th sample of the history, oldest first (i < count_).
  double X(std::size_t i) const { return ring_[(head_ + i) % window_samples_]; }

  DeckPredictorParams p_;
  std::size_t window_samples_;
  std::size_t first_fit_samples_;
  std::int64_t samples_ = 0;
  // The resampled signal, at most the window: a ring of window_samples_ whose oldest is at head_.
  std::vector<double> ring_;
  std::size_t head_ = 0, count_ = 0;
  double next_sample_s_ = 0.0;
  double last_sample_s_ = 0.0;
  bool started_ = false;
  double since_fit_s_ = 0.0;
  bool fitted_ = false;
  double mean_ = 0.0;
  double residual_var_ = 0.0;  // of the fit's one-step errors
  // x[n] - mean = sum_i coef[i] (x[n - 1 - i] - mean), its first coef_size_ (0 before any fit,
  // else the order) held.
  Eigen::VectorXd coef_;
  Eigen::Index coef_size_ = 0;
  // The fit's workspace: the regression's rows and targets (as many as the window gives), the
  // normal matrix and its factorisation, A^T b and the fitted one-step forecasts.
  Eigen::VectorXd rows_buffer_, targets_buffer_, fitted_buffer_;
  Eigen::MatrixXd normal_;
  Eigen::VectorXd normal_rhs_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  mutable std::vector<double> psi_;  // PathError's impulse response
};

}  // namespace shipland::core
