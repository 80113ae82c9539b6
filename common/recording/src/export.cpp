#include <fmt/format.h>

#include <array>
#include <filesystem>
#include <map>
#include <vector>

#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/io/summary_json.hpp"
#include "shipland/io/trajectory_csv.hpp"
#include "shipland/recording/reader.hpp"
#include "shipland/recording/recording.hpp"
#include "shipland/sim/simulator.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::recording {

namespace {

// The sample of that seq, else the newest one before it; null if none.
template <typename T>
const T* AtOrBefore(const std::map<std::int64_t, T>& m, std::int64_t seq) {
  auto it = m.upper_bound(seq);
  if (it == m.begin()) return nullptr;
  return &std::prev(it)->second;
}

// The sample of exactly that seq; null if none.
template <typename T>
const T* Exactly(const std::map<std::int64_t, T>& m, std::int64_t seq) {
  auto it = m.find(seq);
  return it == m.end() ? nullptr : &it->second;
}

// Seqs at or above this are not steps (kNoCommandSeq, "none").
constexpr std::uint64_t kSeqLimit = std::uint64_t{1} << 62;

// The landing's columns of a step: the phase its LandingStatus gives, else the newest status's
// before it (a state the controller passed over, or a step between two statuses of
// timing.status_rate_hz: each change of phase has a status of its own; none before the first),
// the deck forecast of its own status only, the gear on the deck, the landing point on the deck
// as it was.
void AddLanding(const sim::Scenario& s, const msg::LandingStatus* ls,
                const msg::LandingStatus* before, const msg::QuadrotorState& q,
                sim::StepRecord& r) {
  const msg::LandingStatus* phase_of = ls != nullptr ? ls : before;
  r.phase = phase_of != nullptr ? static_cast<sim::LandingPhase>(phase_of->landing_phase())
                                : sim::LandingPhase::kNone;
  r.on_deck = q.on_deck();
  r.forecast = {};
  if (ls != nullptr && ls->forecast_valid()) {
    r.forecast = {true,
                  ls->forecast_horizon_s(),
                  ls->forecast_heave_m(),
                  ls->forecast_heave_rate_mps(),
                  ls->forecast_deck_roll_rad(),
                  ls->forecast_deck_pitch_rad()};
  }
  r.landing_point_E = sim::LandingPointOf(s, r.vessel, r.deck);
  r.horizontal_Dhat = ls != nullptr ? ls->horizontal_dhat() : std::array<double, 2>{};
  r.deck_estimate.reset();
  if (ls != nullptr && ls->deck_estimated()) {
    r.deck_estimate = core::DeckEstimate{ls->deck_estimate(), ls->deck_estimate_sd()};
  }
}

// One trajectory row: the quadrotor's step with the samples its command was computed from.
sim::StepRecord RecordOf(const sim::Scenario& s, std::int64_t seq, const msg::QuadrotorState& q,
                         const msg::VesselState& v, const msg::VesselTruth& vt,
                         const msg::DisturbanceEstimate& e, const msg::ControlCommand& c,
                         const msg::QuadrotorTruth& qt, const msg::LandingStatus* ls,
                         const msg::LandingStatus* before) {
  sim::StepRecord r;
  r.k = seq;
  r.t_s = q.stamp().sim_time_s();
  r.quadrotor = dds::QuadrotorStateFromMsg(q);
  // The vessel as it was: what the air side received less its sensor's error.
  sim::VesselSample vs = dds::VesselSampleFromMsg(v);
  vs.sensor_error = dds::SensorErrorFromMsg(vt);
  r.sensor_error = vs.sensor_error;
  vs = sim::TrueVessel(vs);
  r.vessel = vs.state;
  r.vessel_kinematics = vs.kinematics;
  r.deck = vs.deck;
  r.rel = core::ComputeRelative(s.quadrotor, r.quadrotor, r.vessel_kinematics);
  // Tracking, the controller's own e1 and e2 (in the holds it flies to a held deck: there
  // the error to the deck it had is the one that matters); with a deck sensor, the errors as
  // they were (the controller's are to the deck it measured), as `shipland sim` writes them.
  const bool measured = vt.sensor_error() != std::array<double, 7>{};
  if (ls != nullptr && ls->flight_mode() == 0 && !measured) {
    for (int i = 0; i < 4; ++i) {
      r.rel.e1[i] = ls->e1()[static_cast<std::size_t>(i)];
      r.rel.e2[i] = ls->e2()[static_cast<std::size_t>(i)];
    }
  }
  // The estimate the law used: the controller completes the observer's prediction with its
  // own e2 (docs/modelling.md M12) and says what it used; without its status, the observer's.
  r.Dhat = ls != nullptr ? dds::DhatFromMsg(*ls) : dds::DhatFromMsg(e);
  r.control = dds::ControlOutputFromMsg(c);
  r.input = dds::QuadrotorInputFromMsg(c);
  AddLanding(s, ls, before, q, r);
  const core::QuadrotorDisturbanceTerms truth = dds::QuadrotorTruthFromMsg(qt);
  r.D = sim::TrueLumpedDisturbance(s, r.quadrotor.eta_rad, truth, dds::VesselTruthFromMsg(vt),
                                   r.control, &r.d);
  r.horizontal_D = sim::TrueHorizontalDisturbance(s, r.quadrotor.eta_rad, truth);
  return r;
}

// The trajectory: each quadrotor step with the samples its command was computed from.
void WriteTrajectory(const RecordingReader& rec, const sim::Scenario& s, const std::string& path,
                     sim::SummaryAccumulator& summary, ExportResult& result) {
  const auto quad = rec.Samples<msg::QuadrotorState>();
  const auto vessel = rec.Samples<msg::VesselState>();
  const auto estimate = rec.Samples<msg::DisturbanceEstimate>();
  const auto command = rec.Samples<msg::ControlCommand>();
  const auto quad_truth = rec.Samples<msg::QuadrotorTruth>();
  const auto vessel_truth = rec.Samples<msg::VesselTruth>();

  const auto status = rec.Samples<msg::LandingStatus>();

  io::TrajectoryCsvWriter csv(path);
  // Each quadrotor step with the samples its command was computed from: the vessel state and
  // the estimate that the controller's LandingStatus names (in realtime the vessel numbers its
  // steps from its own start, so VesselState k is not the deck of QuadrotorState k). A step
  // the controller did not answer keeps the vessel offset of the last one it did. A step whose
  // LandingStatus names a sample the recording does not hold (lost on the way to the recorder)
  // is left out and counted: paired with a neighbour, it would show a deck or an estimate the
  // controller never used.
  std::int64_t vessel_offset = 0;
  for (const auto& [seq, q] : quad) {
    const msg::LandingStatus* ls = Exactly(status, seq);
    const msg::LandingStatus* before = ls != nullptr ? nullptr : AtOrBefore(status, seq);
    const msg::VesselState* v = nullptr;
    if (ls != nullptr && ls->vessel_seq() < kSeqLimit) {
      vessel_offset = static_cast<std::int64_t>(ls->vessel_seq()) - seq;
      v = Exactly(vessel, static_cast<std::int64_t>(ls->vessel_seq()));
      if (v == nullptr) {
        ++result.left_out_vessel;
        continue;
      }
    }
    const std::int64_t vseq = seq + vessel_offset;
    if (v == nullptr) v = AtOrBefore(vessel, vseq);
    const auto* vt = AtOrBefore(vessel_truth, vseq);
    const msg::DisturbanceEstimate* e = nullptr;
    if (ls != nullptr && ls->estimate_seq() < kSeqLimit) {
      e = Exactly(estimate, static_cast<std::int64_t>(ls->estimate_seq()));
      if (e == nullptr) {
        ++result.left_out_estimate;
        continue;
      }
    }
    if (e == nullptr) e = AtOrBefore(estimate, seq);
    const auto* c = AtOrBefore(command, seq);
    const auto* qt = AtOrBefore(quad_truth, seq);
    if (!v || !e || !c || !qt || !vt) continue;  // realtime: before the loop closed
    const sim::StepRecord r = RecordOf(s, seq, q, *v, *vt, *e, *c, *qt, ls, before);
    csv.Write(io::RowFromRecord(r));
    summary.Add(r);
    ++result.rows;
  }
  csv.Close();
}

// Non-finite samples in any table (a NaN state the consumers refused is still the run's).
void AddNonFinite(const RecordingReader& rec, ExportResult& result, nlohmann::json& j) {
  nlohmann::json non_finite = nlohmann::json::object();
  std::int64_t first_seq = result.summary.first_non_finite_step.value_or(-1);
  for (const auto& nf : rec.NonFiniteSamples()) {
    nlohmann::json e = {{"topic", nf.topic}, {"samples", nf.samples}, {"injected", nf.injected}};
    if (nf.first_seq >= 0) {
      e["first"] = {{"seq", nf.first_seq}, {"t_s", nf.first_t_s}, {"fields", nf.first_fields}};
      result.summary.finite = false;
      if (first_seq < 0 || nf.first_seq < first_seq) {
        first_seq = nf.first_seq;
        result.first_non_finite = nf.topic + " seq " + std::to_string(nf.first_seq) +
                                  " (t = " + fmt::format("{:.3f}", nf.first_t_s) +
                                  " s): " + nf.first_fields;
        j["first_non_finite"] = {{"step", nf.first_seq},
                                 {"t_s", nf.first_t_s},
                                 {"topic", nf.topic},
                                 {"fields", nf.first_fields}};
      }
    }
    non_finite[nf.table] = e;
  }
  j["finite"] = result.summary.finite;
  j["non_finite"] = non_finite;
}

// What the recording holds: closed, complete, per topic what is stored, missing and lost.
void AddRecording(const RecordingReader& rec, const sim::Scenario& s, ExportResult& result,
                  nlohmann::json& j) {
  result.closed = rec.Closed();
  result.complete = result.closed;
  const std::int64_t last_step = s.ControlSteps();
  nlohmann::json topics = nlohmann::json::object();
  for (auto c : rec.Coverage()) {
    // timing.status_rate_hz: the statuses between two of its periods were never to be
    // published; of those published, the ones not stored are missing.
    if (s.status_rate_hz > 0.0 && c.topic == sim::topology::kLandingStatus) {
      c.missing = c.Lost();
      c.ranges.clear();
    }
    nlohmann::json ranges = nlohmann::json::array();
    for (const auto& [a, b] : c.ranges) ranges.push_back({a, b});
    nlohmann::json t = {{"topic", c.topic},     {"stored", c.stored},
                        {"seqs", c.distinct},   {"last_seq", c.last_seq},
                        {"missing", c.missing}, {"missing_ranges", ranges},
                        {"invalid", c.invalid}, {"refused", c.refused}};
    if (c.published) {
      t["published"] = *c.published;
      t["writer_last_seq"] = *c.writer_last_seq;
      t["lost"] = c.Lost();
      t["unpublished"] = c.Unpublished();
    }
    topics[c.table] = t;
    result.coverage.push_back(c);
    result.missing += c.missing;
    result.lost += c.Lost();
    if (c.last_seq < last_step) result.complete = false;
  }
  j["recording"] = {{"closed", result.closed},
                    {"complete", result.complete},
                    {"missing", result.missing},
                    {"lost", result.lost},
                    {"topics", topics},
                    {"steps_left_out",
                     {{"vessel_state", result.left_out_vessel},
                      {"disturbance_estimate", result.left_out_estimate}}}};
}

}  // namespace

ExportResult Export(const std::string& recording, const std::string& dir, bool per_topic,
                    double wall_time_s) {
  const RecordingReader rec(recording);
  const std::string scenario_file = rec.Meta("scenario_file");
  const std::string mode = rec.Meta("mode");
  const config::ScenarioConfig cfg = rec.Scenario();
  const sim::Scenario& s = cfg.scenario;

  std::filesystem::create_directories(dir);
  sim::SummaryOptions sopt;
  sopt.horizon_s = static_cast<double>(s.ControlSteps()) * s.sim.control_dt_s;
  sim::SummaryAccumulator summary(sopt);
  ExportResult result;
  WriteTrajectory(rec, s, (std::filesystem::path(dir) / "trajectory.csv").string(), summary,
                  result);
  result.summary = summary.Result();
  nlohmann::json j =
      io::SummaryToJson(result.summary, sopt, s, io::RunInfo{scenario_file, mode, wall_time_s});
  if (!result.summary.finite) {
    result.first_non_finite =
        "the trajectory at step " + std::to_string(*result.summary.first_non_finite_step) +
        " (t = " + fmt::format("{:.3f}", result.summary.first_non_finite_t_s) + " s)";
  }
  AddNonFinite(rec, result, j);
  AddRecording(rec, s, result, j);
  if (const auto counted = rec.FindMeta("recorder_counts")) {
    j["recording"]["recorder_counted"] = nlohmann::json::parse(*counted, nullptr, false);
  }
  io::WriteJsonFile((std::filesystem::path(dir) / "summary.json").string(), j);
  if (per_topic) {
    for (const auto& t : rec.ExportableTables()) {
      rec.WriteTableCsv(t, (std::filesystem::path(dir) / (t + ".csv")).string());
    }
  }
  return result;
}

std::vector<std::string> ExportReport(const ExportResult& r, bool* warning) {
  std::vector<std::string> out;
  bool warn = false;
  if (!r.closed) {
    out.push_back(
        "the recording is incomplete: its recorder did not close it (killed or crashed); it "
        "holds what was committed up to then");
    warn = true;
  }
  if (r.closed && !r.complete) {
    std::int64_t last = -1;
    for (const auto& c : r.coverage) last = std::max(last, c.last_seq);
    out.push_back(fmt::format(
        "the recording ends before the horizon: its newest step is {} (the run was stopped, or "
        "a component ended early)",
        last));
    warn = true;
  }
  if (!r.summary.finite) {
    out.push_back(
        "the run is not finite (NaN, infinite or outside the physical envelope): first "
        "at " +
        r.first_non_finite);
    warn = true;
  }
  std::int64_t stored_steps = -1;
  for (const auto& c : r.coverage) {
    if (c.missing == 0) {
      stored_steps = std::max(stored_steps, c.last_seq);
      continue;
    }
    warn = true;
    std::string ranges;
    for (const auto& [a, b] : c.ranges) {
      ranges += (ranges.empty() ? "" : ", ") +
                (a == b ? std::to_string(a) : std::to_string(a) + "-" + std::to_string(b));
    }
    if (c.ranges.size() < static_cast<std::size_t>(c.missing) && c.ranges.size() == 10) {
      ranges += ", ...";
    }
    std::string why;
    if (c.published && *c.writer_last_seq < c.last_seq) {
      // The writer's newest status the recording holds is older than its newest sample (the
      // recorder died before the next one): it cannot tell what was lost after it.
      why = fmt::format(
          "; its writer's newest recorded ComponentStatus is from before seq {} (it had "
          "published {} then): lost on the way or never published cannot be told",
          c.last_seq, *c.published);
    } else if (c.published) {
      why = fmt::format(
          "; its writer published {} of seqs 0-{}: {} lost on the way, {} never "
          "published (steps passed after a stall)",
          *c.published, *c.writer_last_seq, c.Lost(), c.Unpublished());
    }
    out.push_back(fmt::format("recording: {} misses {} of seqs 0-{} ({}){}", c.topic, c.missing,
                              c.last_seq, ranges, why));
  }
  if (r.left_out_vessel > 0 || r.left_out_estimate > 0) {
    out.push_back(fmt::format(
        "trajectory: {} steps left out, whose controller used a sample the recording does not "
        "hold ({} a VesselState, {} a DisturbanceEstimate)",
        r.left_out_vessel + r.left_out_estimate, r.left_out_vessel, r.left_out_estimate));
    warn = true;
  }
  if (!warn) {
    out.push_back(fmt::format("recording: every seq of every per-step topic, 0-{}", stored_steps));
  }
  if (warning != nullptr) *warning = warn;
  return out;
}

}  // namespace shipland::recording
