#include "shipland/core/deck_predictor.hpp"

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
  const auto order = static_cast<Eigen::Index>(p.order);
  const auto rows = static_cast<Eigen::Index>(window_samples_) - order;
  ring_.assign(window_samples_, 0.0);
  coef_ = Eigen::VectorXd::Zero(order);
  rows_buffer_ = Eigen::VectorXd::Zero(rows * order);
  targets_buffer_ = Eigen::VectorXd::Zero(rows);
  fitted_buffer_ = Eigen::VectorXd::Zero(rows);
  normal_ = Eigen::MatrixXd::Zero(order, order);
  normal_rhs_ = Eigen::VectorXd::Zero(order);
  ldlt_ = Eigen::LDLT<Eigen::MatrixXd>(order);
  ldlt_.compute(normal_);  // sizes its own storage once
  Reserve(0);
}

void DeckPredictor::Reserve(int steps) {
  psi_.reserve(static_cast<std::size_t>(std::max(steps, 0)) + 1);
}

void DeckPredictor::Add(double t_s, double value) {
  if (!started_) {
    started_ = true;
    next_sample_s_ = t_s;
  }
  // Half a microsecond of slack: sample times are sums of steps.
  while (t_s >= next_sample_s_ - 5e-7) {
    if (count_ < window_samples_) {
      ring_[(head_ + count_++) % window_samples_] = value;
    } else {  // the oldest gives way
      ring_[head_] = value;
      head_ = (head_ + 1) % window_samples_;
    }
    ++samples_;
    last_sample_s_ = next_sample_s_;
    next_sample_s_ += p_.sample_dt_s;
    since_fit_s_ += p_.sample_dt_s;
    const bool due =
        fitted_ ? since_fit_s_ >= p_.refit_every_s - 5e-7 : count_ >= first_fit_samples_;
    if (due) {
      Refit();
    }
  }
}

void DeckPredictor::Refit() {
  const int p = p_.order;
  const int n = static_cast<int>(count_);
  double sum = 0.0;
  for (std::size_t i = 0; i < count_; ++i) sum += X(i);
  mean_ = sum / n;
  const int rows = n - p;
  // The workspace, as matrices of this fit's size (contiguous, as a matrix of that size is).
  Eigen::Map<Eigen::MatrixXd> A(rows_buffer_.data(), rows, p);
  Eigen::Map<Eigen::VectorXd> b(targets_buffer_.data(), rows);
  Eigen::Map<Eigen::VectorXd> fitted(fitted_buffer_.data(), rows);
  for (int r = 0; r < rows; ++r) {
    for (int i = 0; i < p; ++i) A(r, i) = X(static_cast<std::size_t>(r + p - 1 - i)) - mean_;
    b(r) = X(static_cast<std::size_t>(r + p)) - mean_;
  }
  normal_.noalias() = A.transpose() * A;
  normal_.diagonal().array() += p_.ridge * normal_.trace() / p;
  // A constant signal (a deck in calm water) has nothing to fit: it is forecast constant.
  if (normal_.trace() > 0.0) {
    normal_rhs_.noalias() = A.transpose() * b;
    ldlt_.compute(normal_);
    coef_ = ldlt_.solve(normal_rhs_);
  } else {
    coef_.setZero();
  }
  coef_size_ = p;
  fitted.noalias() = A * coef_;
  residual_var_ = (b - fitted).squaredNorm() / std::max(1, rows - p);
  fitted_ = coef_.allFinite();  // a fit that is not finite gives no forecast
  since_fit_s_ = 0.0;
}

void DeckPredictor::Path(int steps, std::vector<double>& path) const {
  path.clear();
  if (!fitted_ || steps < 0) return;
  const int p = p_.order;
  // y: the newest p samples less the mean, newest last, then the model run forward; y[p - 1 + j]
  // is path[j] less the mean (path[0] the newest sample), the ones before are the history's.
  auto y = [&](int i) {
    return i >= p - 1 ? path[static_cast<std::size_t>(i - (p - 1))]
                      : X(count_ - static_cast<std::size_t>(p - i)) - mean_;
  };
  path.push_back(X(count_ - 1) - mean_);
  for (int s = 0; s < steps; ++s) {
    const int last = p - 1 + s;  // y's newest
    double next = 0.0;
    for (int i = 0; i < p; ++i) next += coef_(i) * y(last - i);
    path.push_back(next);
  }
  for (double& v : path) v += mean_;
}

std::vector<double> DeckPredictor::Path(int steps) const {
  std::vector<double> path;
  Path(steps, path);
  return path;
}

void DeckPredictor::PathError(int steps, std::vector<double>& out) const {
  out.clear();
  if (!fitted_ || steps < 0) return;
  const int p = p_.order;
  psi_.clear();
  psi_.push_back(1.0);
  out.push_back(0.0);
  double sum = 0.0;
  for (int j = 1; j <= steps; ++j) {
    sum += psi_.back() * psi_.back();
    out.push_back(std::sqrt(residual_var_ * sum));
    double next = 0.0;
    for (int i = 1; i <= std::min(j, p); ++i) {
      next += coef_(i - 1) * psi_[static_cast<std::size_t>(j - i)];
    }
    psi_.push_back(next);
  }
}

std::vector<double> DeckPredictor::PathError(int steps) const {
  std::vector<double> out;
  PathError(steps, out);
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
  w.Put(static_cast<std::uint64_t>(count_));  // the history oldest first, as a list
  for (std::size_t i = 0; i < count_; ++i) w.Put(X(i));
  w.Put(next_sample_s_);
  w.Put(last_sample_s_);
  w.Put(started_);
  w.Put(since_fit_s_);
  w.Put(fitted_);
  w.Put(mean_);
  w.Put(residual_var_);
  w.Put(static_cast<std::uint64_t>(coef_size_));
  for (Eigen::Index i = 0; i < coef_size_; ++i) w.Put(coef_(i));
}

void DeckPredictor::Restore(StateReader& r) {
  r.Expect("deck_predictor");
  r.Get(samples_, "deck_predictor samples");
  std::vector<double> history;
  r.Get(history, "deck_predictor history");
  if (history.size() > window_samples_) {
    throw StateError("deck_predictor history: " + std::to_string(history.size()) +
                     " samples, more than its window of " + std::to_string(window_samples_));
  }
  head_ = 0;
  count_ = history.size();
  std::copy(history.begin(), history.end(), ring_.begin());
  r.Get(next_sample_s_, "deck_predictor next_sample_s");
  r.Get(last_sample_s_, "deck_predictor last_sample_s");
  r.Get(started_, "deck_predictor started");
  r.Get(since_fit_s_, "deck_predictor since_fit_s");
  r.Get(fitted_, "deck_predictor fitted");
  r.Get(mean_, "deck_predictor mean");
  r.Get(residual_var_, "deck_predictor residual_var");
  Eigen::VectorXd coef;
  r.Get(coef, "deck_predictor coef");
  for (const double v : {next_sample_s_, last_sample_s_, since_fit_s_, mean_, residual_var_}) {
    if (!std::isfinite(v)) throw StateError("deck_predictor: a time or fit that is not finite");
  }
  if (samples_ < 0 || since_fit_s_ < 0.0 || next_sample_s_ < last_sample_s_ ||
      (samples_ > 0 && next_sample_s_ - last_sample_s_ > 1.5 * p_.sample_dt_s)) {
    throw StateError("deck_predictor: its sample times are not one step apart");
  }
  if ((fitted_ || coef.size() != 0) && coef.size() != p_.order) {
    throw StateError("deck_predictor coef: " + std::to_string(coef.size()) +
                     " coefficients, the order is " + std::to_string(p_.order) +
                     (fitted_ ? "" : " (or none before the first fit)"));
  }
  coef_size_ = coef.size();
  if (coef_size_ > 0) coef_ = coef;
}

}  // namespace shipland::core
