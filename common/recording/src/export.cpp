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

namespace shipland::recording {

namespace {

// The sample of that seq, else the newest one before it; null if none.
template <typename T>
const T* AtOrBefore(const std::map<std::int64_t, T>& m, std::int64_t seq) {
  auto it = m.upper_bound(seq);
  if (it == m.begin()) return nullptr;
  return &std::prev(it)->second;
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
  const auto quad = rec.Samples<msg::QuadrotorState>();
  const auto vessel = rec.Samples<msg::VesselState>();
  const auto estimate = rec.Samples<msg::DisturbanceEstimate>();
  const auto command = rec.Samples<msg::ControlCommand>();
  const auto quad_truth = rec.Samples<msg::QuadrotorTruth>();
  const auto vessel_truth = rec.Samples<msg::VesselTruth>();

  sim::SummaryOptions sopt;
  sopt.horizon_s = static_cast<double>(s.ControlSteps()) * s.sim.control_dt_s;
  sim::SummaryAccumulator summary(sopt);
  io::TrajectoryCsvWriter csv((std::filesystem::path(dir) / "trajectory.csv").string());
  ExportResult result;
  for (const auto& [seq, q] : quad) {
    const auto* v = AtOrBefore(vessel, seq);
    const auto* e = AtOrBefore(estimate, seq);
    const auto* c = AtOrBefore(command, seq);
    const auto* qt = AtOrBefore(quad_truth, seq);
    const auto* vt = AtOrBefore(vessel_truth, seq);
    if (!v || !e || !c || !qt || !vt) continue;  // realtime: before the loop closed
    sim::StepRecord r;
    r.k = seq;
    r.t_s = q.stamp().sim_time_s();
    r.quadrotor = dds::QuadrotorStateFromMsg(q);
    r.vessel = dds::VesselStateFromMsg(*v);
    r.vessel_kinematics = dds::VesselKinematicsFromMsg(*v);
    r.rel = core::ComputeRelative(s.quadrotor, r.quadrotor, r.vessel_kinematics);
    r.Dhat = dds::DhatFromMsg(*e);
    r.control = dds::ControlOutputFromMsg(*c);
    r.input = dds::QuadrotorInputFromMsg(*c);
    r.D = sim::TrueLumpedDisturbance(s, r.quadrotor.eta_rad, dds::QuadrotorTruthFromMsg(*qt),
                                     dds::VesselTruthFromMsg(*vt), r.control, &r.d);
    csv.Write(io::RowFromRecord(r));
    summary.Add(r);
    ++result.rows;
  }
  csv.Close();
  result.summary = summary.Result();
  io::WriteJsonFile(
      (std::filesystem::path(dir) / "summary.json").string(),
      io::SummaryToJson(result.summary, sopt, s, io::RunInfo{scenario_file, mode, wall_time_s}));
  if (per_topic) {
    for (const auto& t : rec.ExportableTables()) {
      rec.WriteTableCsv(t, (std::filesystem::path(dir) / (t + ".csv")).string());
    }
  }
  return result;
}

}  // namespace shipland::recording
