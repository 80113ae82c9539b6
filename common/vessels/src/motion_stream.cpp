// What every vessel motion stream shares, whatever its file: its quantities and their
// envelope, derivatives of logged series, and the heading's unwrapping.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "motion_quantities.hpp"
#include "shipland/vessels/motion_stream.hpp"

namespace shipland::vessels {

namespace detail {

const std::vector<QuantitySpec>& Specs() {
  static const std::vector<QuantitySpec> s = {
      {"t", {{"s", 1.0}}, true, 1.0e9},
      {"x", {{"m", 1.0}, {"ft", kFt}}, false, 1.0e4},
      {"y", {{"m", 1.0}, {"ft", kFt}}, false, 1.0e4},
      {"heave", {{"m", 1.0}, {"ft", kFt}}, true, 30.0},
      {"heading", {{"rad", 1.0}, {"deg", kDeg}}, true, 1.0e4},
      {"surge", {{"mps", 1.0}, {"ftps", kFt}, {"kn", kKnot}}, true, 100.0},
      {"sway", {{"mps", 1.0}, {"ftps", kFt}, {"kn", kKnot}}, true, 100.0},
      {"heave_rate", {{"mps", 1.0}, {"ftps", kFt}}, false, 100.0},
      {"yaw_rate", {{"radps", 1.0}, {"degps", kDeg}}, false, 50.0},
      {"heave_acc", {{"mps2", 1.0}, {"ftps2", kFt}}, false, 1.0e3},
      {"yaw_acc", {{"radps2", 1.0}, {"degps2", kDeg}}, false, 1.0e3},
      {"roll", {{"rad", 1.0}, {"deg", kDeg}}, false, kPi / 2},
      {"pitch", {{"rad", 1.0}, {"deg", kDeg}}, false, kPi / 2},
      {"roll_rate", {{"radps", 1.0}, {"degps", kDeg}}, false, 50.0},
      {"pitch_rate", {{"radps", 1.0}, {"degps", kDeg}}, false, 50.0},
  };
  return s;
}

int UnwrapAngles(std::vector<double>& v, double limit, std::size_t* beyond) {
  int wraps = 0;
  double turns = 0.0, previous = v.empty() ? 0.0 : v.front();
  *beyond = v.size();
  for (std::size_t i = 1; i < v.size(); ++i) {
    const double raw = v[i];
    const double k = -2 * kPi * std::round((raw - previous) / (2 * kPi));
    if (k != 0.0) ++wraps;
    turns += k;
    previous = raw;
    v[i] = raw + turns;
    if (!(std::abs(v[i]) <= limit)) {
      *beyond = i;
      break;
    }
  }
  return wraps;
}

}  // namespace detail

using namespace detail;

// Centred differences of y over t (one-sided at the ends), then a centred moving average over
// a window of w seconds.
std::vector<double> Derivative(const std::vector<double>& t, const std::vector<double>& y,
                               double w) {
  const std::size_t n = t.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? i : i + 1;
    d[i] = (y[b] - y[a]) / (t[b] - t[a]);
  }
  if (w <= 0.0) return d;
  std::vector<double> out(n, 0.0);
  std::size_t lo = 0, hi = 0;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    while (hi < n && t[hi] <= t[i] + w / 2) sum += d[hi++];
    while (t[lo] < t[i] - w / 2) sum -= d[lo++];
    out[i] = sum / static_cast<double>(hi - lo);
  }
  return out;
}

std::string OutsideEnvelope(const MotionSample& m) {
  const auto& specs = Specs();
  const std::pair<Quantity, double> values[] = {{kT, m.t_s},
                                                {kX, m.x2_m},
                                                {kY, m.y2_m},
                                                {kHeave, m.z2_m},
                                                {kHeading, m.psi2_rad},
                                                {kSurge, m.u2_mps},
                                                {kSway, m.v2_mps},
                                                {kHeaveRate, m.w2_mps},
                                                {kYawRate, m.r2_radps},
                                                {kHeaveAcc, m.heave_acc_mps2},
                                                {kYawAcc, m.yaw_acc_radps2}};
  for (const auto& [q, x] : values) {
    if (!(std::abs(x) <= specs[q].max_abs)) {
      std::ostringstream msg;
      msg << specs[q].name << " " << x << " " << specs[q].units[0].name << "; at most "
          << specs[q].max_abs << " " << specs[q].units[0].name << " is allowed (failsafe.envelope)";
      return msg.str();
    }
  }
  for (const auto& [name, x] : {std::pair<const char*, double>{"deck roll", m.roll_rad},
                                {"deck pitch", m.pitch_rad},
                                {"deck roll rate", m.roll_rate_radps},
                                {"deck pitch rate", m.pitch_rate_radps}}) {
    const double limit = std::string(name).find("rate") == std::string::npos ? kPi / 2 : 50.0;
    if (!(std::abs(x) <= limit)) {
      std::ostringstream msg;
      msg << name << " " << x << "; at most " << limit << " is allowed";
      return msg.str();
    }
  }
  return {};
}

int UnwrapHeading(std::vector<MotionSample>& v, const std::string& source) {
  std::vector<double> psi(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) psi[i] = v[i].psi2_rad;
  std::size_t beyond = 0;
  const int wraps = UnwrapAngles(psi, Specs()[kHeading].max_abs, &beyond);
  if (beyond < v.size()) {
    throw StreamError(source + ": sample " + std::to_string(beyond) +
                      ": the heading unwrapped across +-pi reaches " + std::to_string(psi[beyond]) +
                      " rad; at most 10000 rad is allowed");
  }
  for (std::size_t i = 0; i < v.size(); ++i) v[i].psi2_rad = psi[i];
  return wraps;
}

namespace {

// A second-order Butterworth low-pass (the bilinear transform, prewarped) run forward over y
// from rest at y[0], in place.
void LowPass(std::vector<double>& y, double cutoff_hz, double fs_hz) {
  if (y.empty()) return;
  const double K = std::tan(kPi * std::min(cutoff_hz, 0.45 * fs_hz) / fs_hz);
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * K + K * K);
  const double b0 = K * K * norm, b1 = 2.0 * b0, b2 = b0;
  const double a1 = 2.0 * (K * K - 1.0) * norm, a2 = (1.0 - std::sqrt(2.0) * K + K * K) * norm;
  double x1 = y[0], x2 = y[0], y1 = y[0], y2 = y[0];
  for (double& v : y) {
    const double x0 = v;
    const double out = b0 * x0 + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
    x2 = x1;
    x1 = x0;
    y2 = y1;
    y1 = out;
    v = out;
  }
}

}  // namespace

MotionStream Smoothed(const MotionStream& s, double cutoff_hz) {
  MotionStream out = s;
  const std::size_t n = s.samples.size();
  if (n < 3) return out;
  std::vector<double> dt;
  for (std::size_t i = 1; i < n; ++i) dt.push_back(s.samples[i].t_s - s.samples[i - 1].t_s);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  const double fs = 1.0 / dt[dt.size() / 2];
  double MotionSample::*fields[] = {&MotionSample::z2_m,
                                    &MotionSample::w2_mps,
                                    &MotionSample::heave_acc_mps2,
                                    &MotionSample::roll_rad,
                                    &MotionSample::pitch_rad,
                                    &MotionSample::roll_rate_radps,
                                    &MotionSample::pitch_rate_radps};
  std::vector<double> y(n);
  for (double MotionSample::*f : fields) {
    for (std::size_t i = 0; i < n; ++i) y[i] = s.samples[i].*f;
    LowPass(y, cutoff_hz, fs);
    std::reverse(y.begin(), y.end());
    LowPass(y, cutoff_hz, fs);
    std::reverse(y.begin(), y.end());
    for (std::size_t i = 0; i < n; ++i) out.samples[i].*f = y[i];
  }
  std::ostringstream note;
  note << "the deck's truth: heave, roll, pitch and their rates low-passed at " << cutoff_hz
       << " Hz, forward and backward (zero phase)";
  out.notes.push_back(note.str());
  return out;
}

}  // namespace shipland::vessels
