#include "shipland/vessels/vessel_replay.hpp"

#include <algorithm>
#include <filesystem>

#include <spdlog/fmt/fmt.h>

#include "shipland/dds/conversions.hpp"
#include "shipland/recording/reader.hpp"
#include "shipland/recording/recording.hpp"

namespace shipland::vessels {

namespace {

// Keeps the samples that cover [start, end]: from the last one at or before start to the first
// one at or after end.
void Trim(vessels::MotionStream& s, double start, double end) {
  auto& v = s.samples;
  auto first = std::upper_bound(v.begin(), v.end(), start,
                                [](double t, const vessels::MotionSample& m) { return t < m.t_s; });
  if (first != v.begin()) --first;
  auto last = v.end();
  if (end >= 0.0) {
    last = std::lower_bound(first, v.end(), end,
                            [](const vessels::MotionSample& m, double t) { return m.t_s < t; });
    if (last != v.end()) ++last;
  }
  std::vector<vessels::MotionSample> kept(first, last);
  if (kept.empty()) {
    throw vessels::StreamError(s.source + ": no samples between start_s and end_s");
  }
  v.swap(kept);
}

}  // namespace

vessels::MotionSample MotionOf(const msg::VesselState& v) {
  vessels::MotionSample m;
  m.t_s = v.stamp().sim_time_s();
  m.x2_m = v.x2_m();
  m.y2_m = v.y2_m();
  m.z2_m = v.z2_m();
  m.psi2_rad = v.psi2_rad();
  m.u2_mps = v.u2_mps();
  m.v2_mps = v.v2_mps();
  m.w2_mps = v.w2_mps();
  m.r2_radps = v.r2_radps();
  m.heave_acc_mps2 = v.heave_acc_mps2();
  m.yaw_acc_radps2 = v.yaw_acc_radps2();
  m.roll_rad = v.deck_roll_rad();
  m.pitch_rad = v.deck_pitch_rad();
  m.roll_rate_radps = v.deck_roll_rate_radps();
  m.pitch_rate_radps = v.deck_pitch_rate_radps();
  return m;
}

vessels::MotionStream LoadRecordedVesselStream(const std::string& recording) {
  const recording::RecordingReader rec(recording);
  vessels::MotionStream s;
  s.source = recording;
  for (const auto& [seq, v] : rec.Samples<msg::VesselState>()) {
    const vessels::MotionSample m = MotionOf(v);
    if (!s.samples.empty() && m.t_s <= s.samples.back().t_s) continue;  // a repeated step
    s.samples.push_back(m);
  }
  if (s.samples.empty())
    throw recording::RecordingError(recording + ": the recording has no VesselState samples");
  return s;
}

double VesselReplay::StreamTime(double t_run) const {
  return start_s + t_run * (rate > 0.0 ? rate : 1.0);
}

core::VesselDisturbanceTerms VesselReplay::TruthAt(double t) const {
  auto it = std::upper_bound(truth.begin(), truth.end(), t,
                             [](double x, const auto& p) { return x < p.first; });
  if (it == truth.begin()) return {};
  return std::prev(it)->second;
}

namespace {
// The sensor error at stream time t (the sample at or before it), or none.
core::DeckSensorError ErrorAt(const std::vector<std::pair<double, core::DeckSensorError>>& v,
                              double t) {
  auto it =
      std::upper_bound(v.begin(), v.end(), t, [](double x, const auto& p) { return x < p.first; });
  return it == v.begin() ? core::DeckSensorError{} : std::prev(it)->second;
}
}  // namespace

std::optional<sim::VesselSample> VesselReplay::At(double t_run) const {
  const double ts = StreamTime(t_run);
  if (deck_truth) return Measured(ts);
  const auto sample = player.At(ts);
  if (!sample) return std::nullopt;
  sim::VesselSample v = VesselSampleOf(*sample);
  v.truth = TruthAt(ts);
  v.sensor_error = ErrorAt(sensor_error, ts);
  return v;
}

// The log as measured data: the deck quantities of the newest sample latency_s old (before the
// run's first, its first), the rest of the sample and the truth behind the deck (the error)
// from the smoothed log at ts.
std::optional<sim::VesselSample> VesselReplay::Measured(double ts) const {
  const auto truth = deck_truth->At(ts);
  if (!truth) return std::nullopt;
  const double first = player.stream().start_s();
  const auto held = player.Held(std::max(ts - latency_s, std::min(ts, first)));
  if (!held) return std::nullopt;
  sim::VesselSample v = VesselSampleOf(*truth);
  const sim::VesselSample m = VesselSampleOf(*held);
  v.kinematics.z2_m = v.state.z2_m = m.state.z2_m;
  v.kinematics.w2_mps = v.state.w2_mps = m.state.w2_mps;
  v.kinematics.heave_acc_mps2 = m.kinematics.heave_acc_mps2;
  v.deck = m.deck;
  v.sensor_error = sim::DeckErrorOf(v, VesselSampleOf(*truth));
  return v;
}

sim::VesselSample VesselSampleOf(const vessels::MotionSample& m) {
  const vessels::MotionSample* sample = &m;
  sim::VesselSample v;
  v.state.x2_m = sample->x2_m;
  v.state.y2_m = sample->y2_m;
  v.state.z2_m = sample->z2_m;
  v.state.psi2_rad = sample->psi2_rad;
  v.state.u2_mps = sample->u2_mps;
  v.state.v2_mps = sample->v2_mps;
  v.state.w2_mps = sample->w2_mps;
  v.state.r2_radps = sample->r2_radps;
  v.kinematics = core::KinematicsOf(v.state, {sample->heave_acc_mps2, sample->yaw_acc_radps2});
  v.deck = {sample->roll_rad, sample->pitch_rad, sample->roll_rate_radps, sample->pitch_rate_radps};
  return v;
}

std::string VesselReplay::Gap(double t_run) const {
  return fmt::format(
      "{}: the stream has no sample for run time {} s (stream time {} s; it covers {} to {} s "
      "and vessel.source.end is stop)",
      file, t_run, StreamTime(t_run), player.stream().start_s(), player.stream().end_s());
}

VesselReplay OpenVesselReplay(const config::VesselSourceConfig& src) {
  const std::string ext = std::filesystem::path(src.file).extension().string();
  const bool is_recording = ext == ".sqlite" || ext == ".db";
  vessels::MotionStream stream;
  std::vector<std::pair<double, core::VesselDisturbanceTerms>> truth;
  std::vector<std::pair<double, core::DeckSensorError>> sensor_error;
  if (is_recording) {
    stream = LoadRecordedVesselStream(src.file);
    for (const auto& [seq, m] : recording::RecordingReader(src.file).Samples<msg::VesselTruth>()) {
      const double t = m.stamp().sim_time_s();
      if (truth.empty() || t > truth.back().first) {
        truth.emplace_back(t, dds::VesselTruthFromMsg(m));
        sensor_error.emplace_back(t, dds::SensorErrorFromMsg(m));
      }
    }
  } else if (ext == ".mcap") {
    McapVessel m = LoadMcapVessel(src.file, src.topic);
    stream = std::move(m.stream);
    truth = std::move(m.truth);
    sensor_error = std::move(m.sensor_error);
  } else {
    vessels::CsvOptions o;
    o.max_gap_s = src.max_gap_s;
    stream = vessels::LoadMotionCsv(src.file, o);
  }
  Trim(stream, src.start_s, src.end_s);
  const auto interp = src.interpolation == "linear" ? vessels::Interpolation::kLinear
                                                    : vessels::Interpolation::kHermite;
  const auto end = src.end == "hold"   ? vessels::EndPolicy::kHold
                   : src.end == "loop" ? vessels::EndPolicy::kLoop
                                       : vessels::EndPolicy::kStop;
  // A log with no truth of its own is measured data unless declared clean.
  const bool measured = src.noise == "measured" && truth.empty() && sensor_error.empty();
  std::optional<vessels::MotionPlayer> deck_truth;
  if (measured) {
    deck_truth.emplace(vessels::Smoothed(stream, src.smoothing_hz), interp, end);
  }
  VesselReplay r(vessels::MotionPlayer(std::move(stream), interp, end), std::move(truth),
                 src.start_s, src.rate, src.file);
  r.sensor_error = std::move(sensor_error);
  r.deck_truth = std::move(deck_truth);
  r.latency_s = measured ? src.latency_s : 0.0;
  return r;
}

}  // namespace shipland::vessels
