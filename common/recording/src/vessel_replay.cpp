#include "shipland/recording/vessel_replay.hpp"

#include <algorithm>
#include <filesystem>

#include <spdlog/fmt/fmt.h>

#include "codecs.hpp"
#include "shipland/recording/database.hpp"
#include "shipland/recording/recording.hpp"

namespace shipland::recording {

namespace {

// Keeps the samples that cover [start, end]: from the last one at or before start to the first
// one at or after end.
void Trim(replay::MotionStream& s, double start, double end) {
  auto& v = s.samples;
  auto first = std::upper_bound(v.begin(), v.end(), start,
                                [](double t, const replay::MotionSample& m) { return t < m.t_s; });
  if (first != v.begin()) --first;
  auto last = v.end();
  if (end >= 0.0) {
    last = std::lower_bound(first, v.end(), end,
                            [](const replay::MotionSample& m, double t) { return m.t_s < t; });
    if (last != v.end()) ++last;
  }
  std::vector<replay::MotionSample> kept(first, last);
  if (kept.empty()) {
    throw replay::StreamError(s.source + ": no samples between start_s and end_s");
  }
  v.swap(kept);
}

}  // namespace

replay::MotionStream LoadRecordedVesselStream(const std::string& recording) {
  Database db(recording, false);
  Statement q(db,
              "SELECT sim_time_s, x2_m, y2_m, z2_m, psi2_rad, u2_mps, v2_mps, w2_mps, r2_radps, "
              "heave_acc_mps2, yaw_acc_radps2 FROM vessel_state ORDER BY seq");
  replay::MotionStream s;
  s.source = recording;
  while (q.Step()) {
    replay::MotionSample m;
    m.t_s = q.Double(0);
    m.x2_m = q.Double(1);
    m.y2_m = q.Double(2);
    m.z2_m = q.Double(3);
    m.psi2_rad = q.Double(4);
    m.u2_mps = q.Double(5);
    m.v2_mps = q.Double(6);
    m.w2_mps = q.Double(7);
    m.r2_radps = q.Double(8);
    m.heave_acc_mps2 = q.Double(9);
    m.yaw_acc_radps2 = q.Double(10);
    if (!s.samples.empty() && m.t_s <= s.samples.back().t_s) continue;  // a repeated step
    s.samples.push_back(m);
  }
  if (s.samples.empty())
    throw RecordingError(recording + ": the recording has no VesselState samples");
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

std::optional<sim::VesselSample> VesselReplay::At(double t_run) const {
  const double ts = StreamTime(t_run);
  const auto sample = player.At(ts);
  if (!sample) return std::nullopt;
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
  v.truth = TruthAt(ts);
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
  replay::MotionStream stream;
  std::vector<std::pair<double, core::VesselDisturbanceTerms>> truth;
  if (is_recording) {
    stream = LoadRecordedVesselStream(src.file);
    Database db(src.file, false);
    Statement q(
        db,
        "SELECT sim_time_s, d_tf_N_0, d_tf_N_1, d_tf_N_2, d_t4_Nm FROM vessel_truth ORDER BY seq");
    while (q.Step()) {
      core::VesselDisturbanceTerms d;
      d.d_tf = core::Vec3(q.Double(1), q.Double(2), q.Double(3));
      d.d_t4 = q.Double(4);
      if (truth.empty() || q.Double(0) > truth.back().first) truth.emplace_back(q.Double(0), d);
    }
  } else {
    replay::CsvOptions o;
    o.max_gap_s = src.max_gap_s;
    stream = replay::LoadMotionCsv(src.file, o);
  }
  Trim(stream, src.start_s, src.end_s);
  const auto interp = src.interpolation == "linear" ? replay::Interpolation::kLinear
                                                    : replay::Interpolation::kHermite;
  const auto end = src.end == "hold"   ? replay::EndPolicy::kHold
                   : src.end == "loop" ? replay::EndPolicy::kLoop
                                       : replay::EndPolicy::kStop;
  return VesselReplay(replay::MotionPlayer(std::move(stream), interp, end), std::move(truth),
                      src.start_s, src.rate, src.file);
}

}  // namespace shipland::recording
