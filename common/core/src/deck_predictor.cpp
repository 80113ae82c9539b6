#include "shipland/core/deck_predictor.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>

#include "shipland/core/checks.hpp"

namespace shipland::core {

DeckPredictor::DeckPredictor(const DeckPredictorParams& p) : p_(p) {
  RequirePositive("predictor.sample_dt_s", p.sample_dt_s);
  RequirePositive("predictor.window_s", p.window_s);
  RequirePositive("predictor.refit_every_s", p.refit_every_s);
  RequireNonNegative("predictor.ridge", p.ridge);
  if (p.order < 1 || p.order > 500) {
    throw ParameterError("predictor.order: " + std::to_string(p.order) +
                         " is not allowed: must be within [1, 500]");
  }
  if (!(p.window_s / p.sample_dt_s <= 100000.0)) {
    throw ParameterError("predictor.window_s: " + std::to_string(p.window_s) +
                         " is not allowed: at most 100000 samples of sample_dt_s " +
                         std::to_string(p.sample_dt_s) + " s");
  }
  window_samples_ = static_cast<std::size_t>(std::llround(p.window_s / p.sample_dt_s));
  if (window_samples_ < 3 * static_cast<std::size_t>(p.order)) {
    throw ParameterError("predictor.window_s: " + std::to_string(p.window_s) +
                         " is not allowed: must hold at least 3 x order samples (" +
                         std::to_string(3.0 * p.order * p.sample_dt_s) + " s)");
  }
  RequireNonNegative("predictor.first_fit_s", p.first_fit_s);
  first_fit_samples_ = p.first_fit_s > 0.0
                           ? static_cast<std::size_t>(std::llround(p.first_fit_s / p.sample_dt_s))
                           : window_samples_;
  if (first_fit_samples_ < 3 * static_cast<std::size_t>(p.order) ||
      first_fit_samples_ > window_samples_) {
    throw ParameterError("predictor.first_fit_s: " + std::to_string(p.first_fit_s) +
                         " is not allowed: must be within [" +
                         std::to_string(3.0 * p.order * p.sample_dt_s) + ", window_s " +
                         std::to_string(p.window_s) + "] s (0: window_s)");
  }
}

void DeckPredictor::Add(double t_s, double value) {
  if (!started_) {
    started_ = true;
    next_sample_s_ = t_s;
  }
  // Half a microsecond of slack: sample times are sums of steps.
  while (t_s >= next_sample_s_ - 5e-7) {
    x_.push_back(value);
    ++samples_;
    if (x_.size() > window_samples_) x_.pop_front();
    last_sample_s_ = next_sample_s_;
    next_sample_s_ += p_.sample_dt_s;
    since_fit_s_ += p_.sample_dt_s;
    const bool due =
        fitted_ ? since_fit_s_ >= p_.refit_every_s - 5e-7 : x_.size() >= first_fit_samples_;
    if (due) {
      Refit();
    }
  }
}

void DeckPredictor::Refit() {
  const int p = p_.order;
  const int n = static_cast<int>(x_.size());
  double sum = 0.0;
  for (double v : x_) sum += v;
  mean_ = sum / n;
  const int rows = n - p;
  Eigen::MatrixXd A(rows, p);
  Eigen::VectorXd b(rows);
  for (int r = 0; r < rows; ++r) {
    for (int i = 0; i < p; ++i) A(r, i) = x_[static_cast<std::size_t>(r + p - 1 - i)] - mean_;
    b(r) = x_[static_cast<std::size_t>(r + p)] - mean_;
  }
  Eigen::MatrixXd N = A.transpose() * A;
  N.diagonal().array() += p_.ridge * N.trace() / p;
  // A constant signal (a deck in calm water) has nothing to fit: it is forecast constant.
  coef_ = N.trace() > 0.0 ? Eigen::VectorXd(N.ldlt().solve(A.transpose() * b))
                          : Eigen::VectorXd::Zero(p);
  residual_var_ = (b - A * coef_).squaredNorm() / std::max(1, rows - p);
  fitted_ = coef_.allFinite();  // a fit that is not finite gives no forecast
  since_fit_s_ = 0.0;
}

std::vector<double> DeckPredictor::Path(int steps) const {
  if (!fitted_ || steps < 0) return {};
  const int p = p_.order;
  // The newest p samples less the mean, newest last, then the model run forward.
  std::vector<double> y(x_.end() - p, x_.end());
  y.reserve(y.size() + static_cast<std::size_t>(steps));
  for (double& v : y) v -= mean_;
  for (int s = 0; s < steps; ++s) {
    double next = 0.0;
    for (int i = 0; i < p; ++i) next += coef_(i) * y[y.size() - 1 - static_cast<std::size_t>(i)];
    y.push_back(next);
  }
  std::vector<double> path(y.begin() + (p - 1), y.end());
  for (double& v : path) v += mean_;
  return path;
}

std::vector<double> DeckPredictor::PathError(int steps) const {
  if (!fitted_ || steps < 0) return {};
  const int p = p_.order;
  std::vector<double> psi{1.0}, out{0.0};
  double sum = 0.0;
  for (int j = 1; j <= steps; ++j) {
    sum += psi.back() * psi.back();
    out.push_back(std::sqrt(residual_var_ * sum));
    double next = 0.0;
    for (int i = 1; i <= std::min(j, p); ++i) {
      next += coef_(i - 1) * psi[static_cast<std::size_t>(j - i)];
    }
    psi.push_back(next);
  }
  return out;
}

std::optional<double> DeckPredictor::Forecast(double horizon_s) const {
  if (!fitted_ || !(horizon_s >= 0.0)) return std::nullopt;
  const int steps = static_cast<int>(std::ceil(horizon_s / p_.sample_dt_s - 1e-9));
  const std::vector<double> y = Path(steps);
  const double u = horizon_s / p_.sample_dt_s;
  const int lo = std::min(static_cast<int>(std::floor(u)), steps);
  const int hi = std::min(lo + 1, steps);
  const double w = u - lo;
  const double a = y[static_cast<std::size_t>(lo)];
  const double c = y[static_cast<std::size_t>(hi)];
  return a + w * (c - a);
}

void DeckPredictor::Save(StateWriter& w) const {
  w.Tag("deck_predictor");
  w.Put(samples_);
  w.Put(x_);
  w.Put(next_sample_s_);
  w.Put(last_sample_s_);
  w.Put(started_);
  w.Put(since_fit_s_);
  w.Put(fitted_);
  w.Put(mean_);
  w.Put(residual_var_);
  w.Put(coef_);
}

void DeckPredictor::Restore(StateReader& r) {
  r.Expect("deck_predictor");
  r.Get(samples_, "deck_predictor samples");
  r.Get(x_, "deck_predictor history");
  if (x_.size() > window_samples_) {
    throw StateError("deck_predictor history: " + std::to_string(x_.size()) +
                     " samples, more than its window of " + std::to_string(window_samples_));
  }
  r.Get(next_sample_s_, "deck_predictor next_sample_s");
  r.Get(last_sample_s_, "deck_predictor last_sample_s");
  r.Get(started_, "deck_predictor started");
  r.Get(since_fit_s_, "deck_predictor since_fit_s");
  r.Get(fitted_, "deck_predictor fitted");
  r.Get(mean_, "deck_predictor mean");
  r.Get(residual_var_, "deck_predictor residual_var");
  r.Get(coef_, "deck_predictor coef");
  for (const double v : {next_sample_s_, last_sample_s_, since_fit_s_, mean_, residual_var_}) {
    if (!std::isfinite(v)) throw StateError("deck_predictor: a time or fit that is not finite");
  }
  if (samples_ < 0 || since_fit_s_ < 0.0 || next_sample_s_ < last_sample_s_ ||
      (samples_ > 0 && next_sample_s_ - last_sample_s_ > 1.5 * p_.sample_dt_s)) {
    throw StateError("deck_predictor: its sample times are not one step apart");
  }
  if (fitted_ && coef_.size() != p_.order) {
    throw StateError("deck_predictor coef: " + std::to_string(coef_.size()) +
                     " coefficients, the order is " + std::to_string(p_.order));
  }
}

}  // namespace shipland::core
