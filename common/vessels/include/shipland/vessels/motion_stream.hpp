// A recorded vessel motion stream and its playback.
//
// CSV schema (one header row, one row per sample; every column name is a quantity and a unit,
// so units are declared, never guessed):
//   t_s                                 time, strictly increasing                   required
//   heave_m | heave_ft                  heave z2, up                                required
//   heading_rad | heading_deg           heading psi2                                required
//   surge_mps | surge_ftps | surge_kn   surge u2                                    required
//   sway_mps | sway_ftps | sway_kn      sway v2                                     required
//   heave_rate_mps | heave_rate_ftps    heave rate w2                 derived from heave if absent
//   yaw_rate_radps | yaw_rate_degps     yaw rate r2                 derived from heading if absent
//   heave_acc_mps2 | heave_acc_ftps2    heave acceleration       derived from heave rate if absent
//   yaw_acc_radps2 | yaw_acc_degps2     yaw acceleration          derived from yaw rate if absent
//   roll_rad | roll_deg                 deck roll phi2                        level (0) if absent
//   pitch_rad | pitch_deg               deck pitch theta2                     level (0) if absent
//   roll_rate_radps | roll_rate_degps   deck roll rate                 derived from roll if absent
//   pitch_rate_radps | pitch_rate_degps deck pitch rate               derived from pitch if absent
//   x_m | x_ft, y_m | y_ft              horizontal position in E    dead-reckoned if both absent
// Derivation: a centred finite difference (one-sided at the two ends), then a centred moving
// average over derive_window_s. Dead-reckoning: the level-frame velocity of surge, sway and
// heading integrated by the trapezoidal rule from (0, 0) at the first row. Headings are
// unwrapped across +-pi on load.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace shipland::vessels {

// A refused stream; the message names the file, the line and the column.
class StreamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MotionSample {
  double t_s = 0.0;
  double x2_m = 0.0, y2_m = 0.0;
  double z2_m = 0.0;
  double psi2_rad = 0.0;
  double u2_mps = 0.0, v2_mps = 0.0;
  double w2_mps = 0.0;
  double r2_radps = 0.0;
  double heave_acc_mps2 = 0.0;
  double yaw_acc_radps2 = 0.0;
  // The deck's attitude: level where the stream has none (a CSV log, an older recording).
  double roll_rad = 0.0, pitch_rad = 0.0, roll_rate_radps = 0.0, pitch_rate_radps = 0.0;
};

struct MotionStream {
  std::string source;
  std::vector<MotionSample> samples;
  std::vector<std::string> notes;  // what was derived or adjusted on load, and how
  double start_s() const { return samples.front().t_s; }
  double end_s() const { return samples.back().t_s; }
};

// Sizes a motion log may have: a longer file or more rows are refused before they are held.
inline constexpr std::uintmax_t kMaxCsvBytes = std::uintmax_t{1} << 30;
inline constexpr std::size_t kMaxRows = 20'000'000;  // 5.5 h at 1 kHz

struct CsvOptions {
  double max_gap_s = 1.0;         // a longer step between two rows is refused
  double derive_window_s = 0.05;  // moving-average window after differencing
};

// For streams from elsewhere (MCAP): the envelope the CSV reader holds each column to (the
// defaults of failsafe.envelope, deck roll and pitch at most pi/2): empty, or the first value
// outside it ("heave 31 m; at most 30 m is allowed").
std::string OutsideEnvelope(const MotionSample& m);
// Unwraps psi2_rad across +-pi in place (each step between samples taken within +-pi, as the
// CSV reader does); returns the number of wraps. Throws StreamError (naming source) where the
// unwrapped heading leaves the envelope.
int UnwrapHeading(std::vector<MotionSample>& v, const std::string& source);
// Centred finite differences of y over t (one-sided at the two ends), then a centred moving
// average over window_s (0: none): how the CSV reader derives a column it lacks.
std::vector<double> Derivative(const std::vector<double>& t, const std::vector<double>& y,
                               double window_s);

// The stream with its deck quantities (heave, heave rate and acceleration, roll, pitch and
// their rates) low-passed at cutoff_hz without phase: a second-order Butterworth filter run
// forward and then backward over the whole stream (at its median sample spacing, each end
// started at rest on its first value), so that each is attenuated by |H|^2 = 1 / (1 + (f /
// cutoff)^4) and delayed by nothing. Everything else is as it was.
MotionStream Smoothed(const MotionStream& s, double cutoff_hz);

MotionStream LoadMotionCsv(const std::string& path, const CsvOptions& options = {});
MotionStream ParseMotionCsv(const std::string& text, const std::string& source,
                            const CsvOptions& options = {});

enum class Interpolation {
  kLinear,   // every field linear between samples
  kHermite,  // heave and heading cubic Hermite with their rates as slopes; the rates returned
             // are that cubic's derivative, so position and rate stay consistent
};
enum class EndPolicy {
  kStop,  // nothing past the end
  kHold,  // the last sample, unchanged
  kLoop,  // from the start again
};

// Plays a stream: the motion at any stream time, between samples by the chosen interpolation.
// Never extrapolates.
class MotionPlayer {
 public:
  MotionPlayer(MotionStream stream, Interpolation interpolation, EndPolicy end);

  // The motion at stream time t; empty before the start, and past the end with kStop.
  std::optional<MotionSample> At(double t_s) const;
  // The newest sample at or before stream time t, as it is (t_s its own time): a sensor's
  // samples as they were delivered. Empty before the start, and past the end with kStop.
  std::optional<MotionSample> Held(double t_s) const;
  const MotionStream& stream() const { return stream_; }

 private:
  MotionSample Between(std::size_t i, double t_s) const;
  // The stream time a play time t comes to (the end policy applied), or none.
  std::optional<double> StreamTimeOf(double t_s) const;
  // The index of the last sample at or before stream time ts (within the stream).
  std::size_t AtOrBefore(double ts) const;

  MotionStream stream_;
  Interpolation interpolation_;
  EndPolicy end_;
};

}  // namespace shipland::vessels
