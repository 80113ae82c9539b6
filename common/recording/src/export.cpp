#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include "codecs.hpp"
#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/conversions.hpp"
#include "shipland/io/summary_json.hpp"
#include "shipland/io/trajectory_csv.hpp"
#include "shipland/recording/database.hpp"
#include "shipland/recording/recording.hpp"
#include "shipland/sim/simulator.hpp"

namespace shipland::recording {

namespace {

std::string Meta(Database& db, const std::string& key) {
  Statement s(db, "SELECT value FROM meta WHERE key = ?");
  s.Bind(1, key);
  if (!s.Step())
    throw RecordingError(db.path() + ": not a shipland recording (no meta '" + key + "')");
  return s.Text(0);
}

// Every sample of a table, by seq (the first received where a seq repeats).
template <typename T>
std::map<std::int64_t, T> ReadTable(Database& db, const Codec<T>& codec) {
  std::string cols = "seq, sim_time_s, publish_system_ns, publish_steady_ns";
  for (const auto& f : codec.fields) cols += ", " + f.name;
  Statement s(db, "SELECT " + cols + " FROM " + codec.table + " ORDER BY receive_steady_ns");
  std::map<std::int64_t, T> out;
  while (s.Step()) {
    T m;
    m.stamp().seq(static_cast<std::uint64_t>(s.Int(0)));
    m.stamp().sim_time_s(s.Double(1));
    m.stamp().publish_system_ns(s.Int(2));
    m.stamp().publish_steady_ns(s.Int(3));
    for (std::size_t i = 0; i < codec.fields.size(); ++i)
      codec.fields[i].set(m, s.Double(static_cast<int>(4 + i)));
    out.emplace(s.Int(0), std::move(m));
  }
  return out;
}

// The sample of that seq, else the newest one before it; null if none.
template <typename T>
const T* AtOrBefore(const std::map<std::int64_t, T>& m, std::int64_t seq) {
  auto it = m.upper_bound(seq);
  if (it == m.begin()) return nullptr;
  return &std::prev(it)->second;
}

void WriteTableCsv(Database& db, const std::string& table, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw RecordingError(path + ": cannot create");
  Statement s(db, "SELECT * FROM " + table + " ORDER BY rowid");
  const int n = s.Columns();
  for (int i = 0; i < n; ++i) out << (i ? "," : "") << s.ColumnName(i);
  out << '\n';
  char buf[32];
  while (s.Step()) {
    for (int i = 0; i < n; ++i) {
      if (i) out << ',';
      if (s.IsInteger(i)) {
        out << s.Int(i);
      } else {
        const auto r = std::to_chars(buf, buf + sizeof(buf), s.Double(i));
        out.write(buf, r.ptr - buf);
      }
    }
    out << '\n';
  }
  if (!out) throw RecordingError(path + ": write failed");
}

}  // namespace

ExportResult Export(const std::string& recording, const std::string& dir, bool per_topic,
                    double wall_time_s) {
  if (!std::filesystem::exists(recording)) throw RecordingError(recording + ": no such file");
  Database db(recording, false);
  const std::string scenario_file = Meta(db, "scenario_file");
  const std::string mode = Meta(db, "mode");
  const config::ScenarioConfig cfg =
      config::LoadScenarioText(Meta(db, "scenario_yaml"), scenario_file + " (as recorded)");
  const sim::Scenario& s = cfg.scenario;

  std::filesystem::create_directories(dir);
  const auto quad = ReadTable(db, QuadrotorStateCodec());
  const auto vessel = ReadTable(db, VesselStateCodec());
  const auto estimate = ReadTable(db, DisturbanceEstimateCodec());
  const auto command = ReadTable(db, ControlCommandCodec());
  const auto quad_truth = ReadTable(db, QuadrotorTruthCodec());
  const auto vessel_truth = ReadTable(db, VesselTruthCodec());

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
    Statement tables(db, "SELECT table_name FROM topics");
    while (tables.Step()) {
      const std::string t = tables.Text(0);
      WriteTableCsv(db, t, (std::filesystem::path(dir) / (t + ".csv")).string());
    }
    WriteTableCsv(db, "component_status",
                  (std::filesystem::path(dir) / "component_status.csv").string());
  }
  return result;
}

}  // namespace shipland::recording
