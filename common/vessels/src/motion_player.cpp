#include <algorithm>
#include <cmath>

#include "shipland/vessels/motion_stream.hpp"

namespace shipland::vessels {

MotionPlayer::MotionPlayer(MotionStream stream, Interpolation interpolation, EndPolicy end)
    : stream_(std::move(stream)), interpolation_(interpolation), end_(end) {
  if (stream_.samples.empty()) throw StreamError(stream_.source + ": the stream has no samples");
}

std::optional<double> MotionPlayer::StreamTimeOf(double t) const {
  const double start = stream_.start_s(), end = stream_.end_s();
  if (t < start) return std::nullopt;
  if (t <= end) return t;
  if (end_ == EndPolicy::kStop) return std::nullopt;
  if (end_ == EndPolicy::kHold) return end;
  const double period = end - start;
  if (period <= 0.0) return start;
  return start + std::fmod(t - start, period);
}

std::size_t MotionPlayer::AtOrBefore(double ts) const {
  const auto& s = stream_.samples;
  const auto it = std::upper_bound(s.begin(), s.end(), ts,
                                   [](double x, const MotionSample& m) { return x < m.t_s; });
  return static_cast<std::size_t>(it - s.begin()) - 1;
}

std::optional<MotionSample> MotionPlayer::At(double t) const {
  const std::optional<double> ts = StreamTimeOf(t);
  if (!ts) return std::nullopt;
  const auto& s = stream_.samples;
  const std::size_t i = AtOrBefore(*ts);
  MotionSample m = (i + 1 == s.size() || s[i].t_s == *ts) ? s[i] : Between(i, *ts);
  m.t_s = t;
  return m;
}

std::optional<MotionSample> MotionPlayer::Held(double t) const {
  const std::optional<double> ts = StreamTimeOf(t);
  if (!ts) return std::nullopt;
  return stream_.samples[AtOrBefore(*ts)];
}

MotionSample MotionPlayer::Between(std::size_t i, double t) const {
  const MotionSample& a = stream_.samples[i];
  const MotionSample& b = stream_.samples[i + 1];
  const double h = b.t_s - a.t_s;
  const double u = (t - a.t_s) / h;
  auto lerp = [u](double x, double y) { return x + u * (y - x); };
  MotionSample m;
  m.x2_m = lerp(a.x2_m, b.x2_m);
  m.y2_m = lerp(a.y2_m, b.y2_m);
  m.z2_m = lerp(a.z2_m, b.z2_m);
  m.psi2_rad = lerp(a.psi2_rad, b.psi2_rad);
  m.u2_mps = lerp(a.u2_mps, b.u2_mps);
  m.v2_mps = lerp(a.v2_mps, b.v2_mps);
  m.w2_mps = lerp(a.w2_mps, b.w2_mps);
  m.r2_radps = lerp(a.r2_radps, b.r2_radps);
  m.heave_acc_mps2 = lerp(a.heave_acc_mps2, b.heave_acc_mps2);
  m.yaw_acc_radps2 = lerp(a.yaw_acc_radps2, b.yaw_acc_radps2);
  m.roll_rad = lerp(a.roll_rad, b.roll_rad);
  m.pitch_rad = lerp(a.pitch_rad, b.pitch_rad);
  m.roll_rate_radps = lerp(a.roll_rate_radps, b.roll_rate_radps);
  m.pitch_rate_radps = lerp(a.pitch_rate_radps, b.pitch_rate_radps);
  if (interpolation_ == Interpolation::kHermite) {
    // Cubic Hermite basis and its derivative in u.
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u;
    const double h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    const double d00 = 6 * u2 - 6 * u, d10 = 3 * u2 - 4 * u + 1;
    const double d01 = -6 * u2 + 6 * u, d11 = 3 * u2 - 2 * u;
    auto cubic = [&](double p0, double m0, double p1, double m1, double* rate) {
      *rate = (d00 * p0 + d10 * h * m0 + d01 * p1 + d11 * h * m1) / h;
      return h00 * p0 + h10 * h * m0 + h01 * p1 + h11 * h * m1;
    };
    m.z2_m = cubic(a.z2_m, a.w2_mps, b.z2_m, b.w2_mps, &m.w2_mps);
    m.psi2_rad = cubic(a.psi2_rad, a.r2_radps, b.psi2_rad, b.r2_radps, &m.r2_radps);
    m.roll_rad =
        cubic(a.roll_rad, a.roll_rate_radps, b.roll_rad, b.roll_rate_radps, &m.roll_rate_radps);
    m.pitch_rad = cubic(a.pitch_rad, a.pitch_rate_radps, b.pitch_rad, b.pitch_rate_radps,
                        &m.pitch_rate_radps);
  }
  return m;
}

}  // namespace shipland::vessels
