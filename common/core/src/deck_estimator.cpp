#include "shipland/core/deck_estimator.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "shipland/core/checks.hpp"
#include "shipland/core/lti.hpp"

namespace shipland::core {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;
// Mean periods the adaptation may choose: a ship's deck moves between these.
constexpr double kShortestPeriod_s = 1.5, kLongestPeriod_s = 30.0;

// The stationary covariance of [s, s', f, g] at omega w and damping z for a unit forcing
// intensity: the continuous Lyapunov equation A P + P A^T + e4 e4^T = 0, solved through its
// Kronecker form.
Eigen::Matrix4d UnitCovariance(double w, double z) {
  Eigen::Matrix4d A;
  A << 0, 1, 0, 0, -w * w, -2 * z * w, 1, 0, 0, 0, -w, 1, 0, 0, 0, -w;
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  Eigen::Matrix<double, 16, 16> K;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) K.block<4, 4>(4 * i, 4 * j) = I(i, j) * A + A(i, j) * I;
  }
  Eigen::Matrix<double, 16, 1> b = Eigen::Matrix<double, 16, 1>::Zero();
  b(15) = -1.0;  // vec(e4 e4^T), column-major
  const Eigen::Matrix<double, 16, 1> p = K.fullPivLu().solve(b);
  return Eigen::Map<const Eigen::Matrix4d>(p.data());
}

}  // namespace

double WaveChannel::MeanFrequencyRatio(double damping) {
  const Eigen::Matrix4d unit = UnitCovariance(1.0, damping);
  return std::sqrt(unit(1, 1) / unit(0, 0));
}

WaveChannel::WaveChannel(const Noise& noise, double step_s) : noise_(noise), step_s_(step_s) {
  RequirePositive("the deck estimator's step", step_s);
}

void WaveChannel::SetModel(double omega, double damping, double variance, double gain) {
  omega_ = omega;
  damping_ = damping;
  variance_ = std::max(variance, 1e-12);
  gain_ = gain;
  const Eigen::Matrix4d unit = UnitCovariance(omega_, damping_);
  forcing_q_ = gain_ * variance_ / unit(0, 0);
  stationary_ = forcing_q_ * unit;
  for (Step& s : cache_) s.n = -1;
  n_ahead_ = -1;
}

const WaveChannel::Step& WaveChannel::Discrete(std::int64_t n) {
  for (const Step& s : cache_) {
    if (s.n == n) return s;
  }
  Mat A = Mat::Zero();
  A(1, 2) = 1.0;
  A(2, 1) = -omega_ * omega_;
  A(2, 2) = -2.0 * damping_ * omega_;
  A(2, 3) = 1.0;
  A(3, 3) = -omega_;
  A(3, 4) = 1.0;
  A(4, 4) = -omega_;
  Mat Qc = Mat::Zero();
  Qc(0, 0) = noise_.mean_drift * noise_.mean_drift;
  Qc(4, 4) = forcing_q_;
  Step& s = cache_[next_slot_];
  next_slot_ = (next_slot_ + 1) % cache_.size();
  s.n = n;
  DiscretiseLti<5>(A, Qc, static_cast<double>(n) * step_s_, s.F, s.Q);
  return s;
}

void WaveChannel::Start(double position, double rate) {
  // The mean at the first position, the oscillation at its stationary spread about it.
  x_ << position, 0.0, noise_.rate >= 0.0 ? rate : 0.0, 0.0, 0.0;
  P_ = Mat::Zero();
  P_.block<4, 4>(1, 1) = stationary_;
  P_(0, 0) = stationary_(0, 0);
  if (noise_.rate >= 0.0) {
    P_.row(2).setZero();
    P_.col(2).setZero();
    P_(2, 2) = noise_.rate * noise_.rate;
  }
  n_ahead_ = -1;
}

void WaveChannel::Predict(std::int64_t n) {
  if (n <= 0) return;
  const Step& s = Discrete(n);
  x_ = s.F * x_;
  P_ = s.F * P_ * s.F.transpose() + s.Q;
  n_ahead_ = -1;
}

WaveChannel::Vec WaveChannel::AccRow() const {
  Vec h;
  h << 0.0, -omega_ * omega_, -2.0 * damping_ * omega_, 1.0, 0.0;
  return h;
}

namespace {
WaveChannel::Vec Row(int i, int j = -1) {
  WaveChannel::Vec h = WaveChannel::Vec::Zero();
  h(i) = 1.0;
  if (j >= 0) h(j) = 1.0;
  return h;
}
}  // namespace

double WaveChannel::Scalar(const Vec& h, double y, double r2) {
  const Vec Ph = P_ * h;
  const double S = h.dot(Ph) + r2;
  if (!(S > 0.0)) return 0.0;
  const Vec K = Ph / S;
  const double innovation = y - h.dot(x_);
  x_ += K * innovation;
  const Mat IKH = Mat::Identity() - K * h.transpose();
  P_ = IKH * P_ * IKH.transpose() + (r2 * K) * K.transpose();  // Joseph form
  return innovation * innovation / S;
}

double WaveChannel::TakeInnovationRatio() {
  const double r = nis_count_ > 0 ? nis_sum_ / static_cast<double>(nis_count_) : 0.0;
  nis_sum_ = 0.0;
  nis_count_ = 0;
  return r;
}

void WaveChannel::Update(double position, double rate, double acc) {
  Scalar(Row(0, 1), position, noise_.position * noise_.position);
  if (noise_.rate >= 0.0) {
    nis_sum_ += Scalar(Row(2), rate, noise_.rate * noise_.rate);
    ++nis_count_;
  }
  if (noise_.acc >= 0.0) {
    nis_sum_ += Scalar(AccRow(), acc, noise_.acc * noise_.acc);
    ++nis_count_;
  }
  n_ahead_ = -1;
}

WaveChannel::Output WaveChannel::Ahead(std::int64_t n) {
  n = std::max<std::int64_t>(n, 0);
  if (n_ahead_ < 0 || n < n_ahead_) {
    n_ahead_ = 0;
    x_ahead_ = x_;
    P_ahead_ = P_;
  }
  if (n > n_ahead_) {
    const Step& s = Discrete(n - n_ahead_);
    x_ahead_ = s.F * x_ahead_;
    P_ahead_ = s.F * P_ahead_ * s.F.transpose() + s.Q;
    n_ahead_ = n;
  }
  const Vec hp = Row(0, 1), ha = AccRow();
  Output o;
  o.position = hp.dot(x_ahead_);
  o.rate = x_ahead_(2);
  o.acc = ha.dot(x_ahead_);
  o.position_sd = std::sqrt(std::max(0.0, hp.dot(P_ahead_ * hp)));
  o.rate_sd = std::sqrt(std::max(0.0, P_ahead_(2, 2)));
  o.acc_sd = std::sqrt(std::max(0.0, ha.dot(P_ahead_ * ha)));
  return o;
}

void WaveChannel::Save(StateWriter& w) const {
  w.Put(omega_);
  w.Put(damping_);
  w.Put(variance_);
  w.Put(gain_);
  w.Put(nis_sum_);
  w.Put(nis_count_);
  w.Put(x_);
  w.Put(P_);
  w.Put(n_ahead_);
  w.Put(x_ahead_);
  w.Put(P_ahead_);
}

void WaveChannel::Restore(StateReader& r) {
  const double omega = r.Get<double>("wave channel omega");
  const double damping = r.Get<double>("wave channel damping");
  const double variance = r.Get<double>("wave channel variance");
  const double gain = r.Get<double>("wave channel gain");
  SetModel(omega, damping, variance, gain);
  r.Get(nis_sum_, "wave channel innovations");
  r.Get(nis_count_, "wave channel innovations");
  r.Get(x_, "wave channel state");
  r.Get(P_, "wave channel covariance");
  // Where Ahead had carried the posterior (a prediction made in one jump differs in its last
  // bits from one made step by step).
  r.Get(n_ahead_, "wave channel steps ahead");
  r.Get(x_ahead_, "wave channel state ahead");
  r.Get(P_ahead_, "wave channel covariance ahead");
}

// --- DeckEstimator ---------------------------------------------------------------------------

DeckEstimator::DeckEstimator(const DeckEstimatorParams& p) : p_(p) {
  RequirePositive("vessel.estimator step", p.step_s);
  RequireNonNegative("vessel.estimator.latency_s", p.latency_s);
  RequireNonNegative("vessel.estimator.period_s", p.period_s);
  RequirePositive("vessel.estimator.prior_period_s", p.prior_period_s);
  RequirePositive("vessel.estimator.damping", p.damping);
  RequirePositive("vessel.estimator.adapt_window_s", p.adapt_window_s);
  latency_steps_ = std::llround(p.latency_s / p.step_s);
  frequency_ratio_ = WaveChannel::MeanFrequencyRatio(p.damping);
  auto noise = [](double pos, double rate, bool fuse_rate, double acc, bool fuse_acc, double drift,
                  double prior_rms) {
    WaveChannel::Noise n;
    n.position = pos;
    n.rate = fuse_rate ? rate : -1.0;
    n.acc = fuse_acc ? acc : -1.0;
    n.mean_drift = drift;
    n.prior_variance = prior_rms * prior_rms;
    return n;
  };
  channels_[0] = WaveChannel(
      noise(p.heave_noise_m, p.heave_rate_noise_mps, p.fuse_heave_rate, p.heave_acc_noise_mps2,
            p.fuse_heave_acc, p.heave_mean_drift_m, p.prior_heave_rms_m),
      p.step_s);
  for (int c = 1; c < 3; ++c) {
    channels_[c] =
        WaveChannel(noise(p.attitude_noise_rad, p.attitude_rate_noise_radps, p.fuse_attitude_rates,
                          0.0, false, p.attitude_mean_drift_rad, p.prior_attitude_rms_rad),
                    p.step_s);
  }
  const double w = kTwoPi / (p.period_s > 0.0 ? p.period_s : p.prior_period_s);
  for (int c = 0; c < 3; ++c) {
    const double prior = c == 0 ? p.prior_heave_rms_m : p.prior_attitude_rms_rad;
    channels_[c].SetModel(w, p.damping, prior * prior);
    m_pos_[c] = prior * prior;
    m_rate_[c] = w * w * prior * prior;
  }
}

void DeckEstimator::Add(std::int64_t taken, const DeckValues& y) {
  const double pos[3] = {y[kHeave], y[kRoll], y[kPitch]};
  const double rate[3] = {y[kHeaveRate], y[kRollRate], y[kPitchRate]};
  if (!started_) {
    for (int c = 0; c < 3; ++c) channels_[c].Start(pos[c], rate[c]);
    started_ = true;
    last_taken_ = taken;
    return;
  }
  if (taken <= last_taken_) return;  // a repeated or older sample
  const double dt = static_cast<double>(taken - last_taken_) * p_.step_s;
  data_s_ += dt;
  since_adapt_s_ += dt;
  const double a = std::min(1.0, std::max(dt / p_.adapt_window_s, dt / data_s_));
  const bool fused_rate[3] = {p_.fuse_heave_rate, p_.fuse_attitude_rates, p_.fuse_attitude_rates};
  for (int c = 0; c < 3; ++c) {
    WaveChannel& ch = channels_[c];
    ch.Predict(taken - last_taken_);
    const double e = pos[c] - ch.x()(0);
    const double r = fused_rate[c] ? rate[c] : ch.x()(2);
    m_pos_[c] += a * (e * e - m_pos_[c]);
    m_rate_[c] += a * (r * r - m_rate_[c]);
    ch.Update(pos[c], rate[c], c == 0 ? y[kHeaveAcc] : 0.0);
  }
  last_taken_ = taken;
  if (data_s_ >= 0.25 * p_.adapt_window_s && since_adapt_s_ >= p_.adapt_every_s) Adapt();
}

void DeckEstimator::Adapt() {
  since_adapt_s_ = 0.0;
  const double pos_noise[3] = {p_.heave_noise_m, p_.attitude_noise_rad, p_.attitude_noise_rad};
  const double rate_noise[3] = {p_.fuse_heave_rate ? p_.heave_rate_noise_mps : 0.0,
                                p_.fuse_attitude_rates ? p_.attitude_rate_noise_radps : 0.0,
                                p_.fuse_attitude_rates ? p_.attitude_rate_noise_radps : 0.0};
  for (int c = 0; c < 3; ++c) {
    const double floor = 1e-4 * pos_noise[c] * pos_noise[c] + 1e-14;
    const double var = std::max(m_pos_[c] - pos_noise[c] * pos_noise[c], floor);
    double w = kTwoPi / p_.prior_period_s;
    if (p_.period_s > 0.0) {
      w = kTwoPi / p_.period_s;
    } else {
      const double rate_var = std::max(m_rate_[c] - rate_noise[c] * rate_noise[c], 0.0);
      // The model's own mean frequency is omega times MeanFrequencyRatio.
      w = std::clamp(std::sqrt(rate_var / var) / frequency_ratio_, kTwoPi / kLongestPeriod_s,
                     kTwoPi / kShortestPeriod_s);
    }
    // Covariance matching: where the rate and acceleration updates are larger than the model
    // predicted (their mean normalised innovation squared above 1), the forcing is raised by
    // the square root of the ratio each adaptation (never below the variance's own, at most
    // 1e4 times it), so that a motion whose rates change faster than one oscillator's spectrum
    // says is followed by its measurements rather than the model.
    const double ratio = channels_[c].TakeInnovationRatio();
    const double gain =
        ratio > 0.0 ? std::clamp(channels_[c].gain() * std::sqrt(ratio), 1.0, 1e4) : 1.0;
    channels_[c].SetModel(w, p_.damping, var, gain);
  }
}

DeckEstimate DeckEstimator::At(std::int64_t k) {
  DeckEstimate e;
  const std::int64_t n = k - last_taken_;
  const WaveChannel::Output h = channels_[0].Ahead(n);
  const WaveChannel::Output r = channels_[1].Ahead(n);
  const WaveChannel::Output p = channels_[2].Ahead(n);
  e.value = {h.position, h.rate, h.acc, r.position, p.position, r.rate, p.rate};
  e.sd = {h.position_sd, h.rate_sd, h.acc_sd, r.position_sd, p.position_sd, r.rate_sd, p.rate_sd};
  return e;
}

double DeckEstimator::period_s(int c) const {
  return kTwoPi / channels_[c].omega();
}
double DeckEstimator::rms(int c) const {
  return std::sqrt(channels_[c].variance());
}

void DeckEstimator::Save(StateWriter& w) const {
  w.Tag("deck estimator");
  w.Put(started_);
  w.Put(last_taken_);
  w.Put(m_pos_);
  w.Put(m_rate_);
  w.Put(data_s_);
  w.Put(since_adapt_s_);
  for (const WaveChannel& c : channels_) c.Save(w);
}

void DeckEstimator::Restore(StateReader& r) {
  r.Expect("deck estimator");
  started_ = r.Bool("deck estimator started");
  r.Get(last_taken_, "deck estimator last sample");
  r.Get(m_pos_, "deck estimator moments");
  r.Get(m_rate_, "deck estimator moments");
  r.Get(data_s_, "deck estimator data");
  r.Get(since_adapt_s_, "deck estimator adaptation");
  for (WaveChannel& c : channels_) c.Restore(r);
}

}  // namespace shipland::core
