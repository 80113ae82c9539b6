// The deck as the air side estimates it (docs/modelling.md E1-E4): from the ship's deck samples
// as they arrive (late, noisy, at the ship's rate) a Kalman filter per channel (heave, roll,
// pitch) on a wave-motion model gives the motion, its rate and acceleration at any later
// control step, with its own error covariance. Each channel's motion is the channel's mean (a
// slow random walk: a draft, a list, a trim) plus a damped oscillator at the motion's mean
// frequency driven by a first-order Gauss-Markov force; its frequency and variance are taken
// from the samples themselves (second moments over the last adapt_window_s) unless given.
// Times are whole control steps; nothing allocates after construction.
#pragma once

#include <array>
#include <cstdint>

#include "shipland/core/state_io.hpp"
#include "shipland/core/types.hpp"

namespace shipland::core {

struct DeckEstimatorParams {
  double step_s = 0.001;        // the control step: every time is a whole number of these
  double latency_s = 0.05;      // from a sample's measurement to its delivery to the air side
  double period_s = 0.0;        // the motion's mean period (> 0: fixed; 0: from the samples)
  double prior_period_s = 8.0;  // ... until adapt_window_s / 4 of samples have come
  double damping = 0.3;         // of the oscillator: the motion's spectral width
  double adapt_window_s = 60.0;
  double adapt_every_s = 2.0;
  // What the measurement noise is believed to be (RMS); a rate or acceleration not fused is
  // left to the model (a log that derives it from the positions carries no news in it).
  double heave_noise_m = 0.05;
  double heave_rate_noise_mps = 0.02;
  double heave_acc_noise_mps2 = 0.05;
  double attitude_noise_rad = 0.05 * 3.14159265358979323846 / 180.0;
  double attitude_rate_noise_radps = 0.1 * 3.14159265358979323846 / 180.0;
  bool fuse_heave_rate = true, fuse_heave_acc = true, fuse_attitude_rates = true;
  // The mean's random walk, per square root of a second.
  double heave_mean_drift_m = 0.001;
  double attitude_mean_drift_rad = 0.0001;
  // The motion's RMS assumed before the samples tell (the first fit's variance).
  double prior_heave_rms_m = 1.0;
  double prior_attitude_rms_rad = 0.02;
};

// A deck sample's seven quantities, in DeckSensorError's order.
enum DeckQuantity { kHeave, kHeaveRate, kHeaveAcc, kRoll, kPitch, kRollRate, kPitchRate };
using DeckValues = std::array<double, 7>;

struct DeckEstimate {
  DeckValues value{};  // by DeckQuantity
  DeckValues sd{};     // the filter's standard deviation of each
};

// One channel: state [mean, s, s', f, g] with s'' = -w^2 s - 2 z w s' + f, f' = -w f + g and
// g' = -w g + noise: a damped oscillator driven by a twice low-passed white noise, so that the
// motion's jerk is finite (a deck's motion has little above a few rad/s).
class WaveChannel {
 public:
  using Vec = Eigen::Matrix<double, 5, 1>;
  using Mat = Eigen::Matrix<double, 5, 5>;
  struct Noise {
    double position = 0.0, rate = -1.0, acc = -1.0;  // RMS; < 0: not measured
    double mean_drift = 0.0;                         // per sqrt(s)
    double prior_variance = 1.0;
  };
  WaveChannel() = default;
  WaveChannel(const Noise& noise, double step_s);
  // The oscillator at omega with the given damping and stationary variance of s, its forcing
  // intensity times gain (1: the variance's own; more where the motion's rate and acceleration
  // change faster than the oscillator's spectrum says).
  void SetModel(double omega_radps, double damping, double variance, double gain = 1.0);
  // The mean normalised innovation squared of the rate and acceleration updates since the last
  // call (1 for a model whose covariance is right; 0 before any), and starts over.
  double TakeInnovationRatio();
  double gain() const { return gain_; }
  // Starts the filter from a first sample (position, and its rate where measured).
  void Start(double position, double rate);
  // The posterior moved n steps on (n >= 0).
  void Predict(std::int64_t n);
  // One sample: each measured quantity in turn (rate and acc ignored where not measured).
  void Update(double position, double rate, double acc);
  // The state and covariance n steps after the posterior, moved one step at a time from the
  // last At (a later n) or from the posterior.
  struct Output {
    double position = 0.0, rate = 0.0, acc = 0.0;
    double position_sd = 0.0, rate_sd = 0.0, acc_sd = 0.0;
  };
  Output Ahead(std::int64_t n);
  double omega() const { return omega_; }
  // The model's mean frequency sqrt(var(s') / var(s)) at omega 1 (it scales with omega).
  static double MeanFrequencyRatio(double damping);
  double variance() const { return variance_; }
  const Vec& x() const { return x_; }
  const Mat& P() const { return P_; }
  void Save(StateWriter& w) const;
  void Restore(StateReader& r);

 private:
  struct Step {
    std::int64_t n = -1;
    Mat F = Mat::Identity(), Q = Mat::Zero();
  };
  const Step& Discrete(std::int64_t n);
  // One scalar update; returns its normalised innovation squared.
  double Scalar(const Vec& h, double y, double r2);
  Vec AccRow() const;

  Noise noise_;
  double step_s_ = 0.001;
  double omega_ = 1.0, damping_ = 0.3, variance_ = 1.0, forcing_q_ = 1.0, gain_ = 1.0;
  double nis_sum_ = 0.0;
  std::int64_t nis_count_ = 0;
  Eigen::Matrix4d stationary_ = Eigen::Matrix4d::Identity();  // of [s, s', f, g]
  Vec x_ = Vec::Zero();
  Mat P_ = Mat::Identity();
  // Ahead's state: the posterior carried n_ahead_ steps on.
  std::int64_t n_ahead_ = 0;
  Vec x_ahead_ = Vec::Zero();
  Mat P_ahead_ = Mat::Identity();
  std::array<Step, 6> cache_{};  // discretisations by step count, replaced in turn
  std::size_t next_slot_ = 0;
};

class DeckEstimator {
 public:
  explicit DeckEstimator(const DeckEstimatorParams& p);
  // A sample measured at step taken (its delivery less the latency, in whole steps).
  void Add(std::int64_t taken, const DeckValues& measured);
  // Whether a sample has come.
  bool ready() const { return started_; }
  // The deck at step k (k >= the newest sample's step; an earlier k gives the newest's).
  DeckEstimate At(std::int64_t k);
  // The latency in whole steps.
  std::int64_t latency_steps() const { return latency_steps_; }
  const DeckEstimatorParams& params() const { return p_; }
  // The channels' models now: mean period (s) and RMS of each.
  double period_s(int channel) const;
  double rms(int channel) const;
  void Save(StateWriter& w) const;
  void Restore(StateReader& r);

 private:
  void Adapt();
  DeckEstimatorParams p_;
  std::int64_t latency_steps_ = 0;
  double frequency_ratio_ = 1.0;         // WaveChannel::MeanFrequencyRatio(damping)
  std::array<WaveChannel, 3> channels_;  // heave, roll, pitch
  bool started_ = false;
  std::int64_t last_taken_ = 0;
  // Second moments over adapt_window_s: of each channel's position about its mean, and rate.
  std::array<double, 3> m_pos_{}, m_rate_{};
  double data_s_ = 0.0, since_adapt_s_ = 0.0;
};

}  // namespace shipland::core
