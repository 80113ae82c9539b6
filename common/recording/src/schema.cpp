#include "shipland/recording/schema.hpp"

#include "shipland/recording/database.hpp"

#include <algorithm>
#include <stdexcept>

namespace shipland::recording {

std::string TableSchema::Create() const {
  std::string cols;
  for (const auto& c : columns) cols += (cols.empty() ? "" : ", ") + c.name + " " + c.type;
  return "CREATE TABLE " + name + "(" + cols + ")";
}

std::string TableSchema::Insert() const {
  std::string marks;
  for (std::size_t i = 0; i < columns.size(); ++i) marks += i == 0 ? "?" : ", ?";
  return "INSERT INTO " + name + " VALUES(" + marks + ")";
}

std::string TableSchema::Select(const std::string& tail) const {
  std::string cols;
  for (const auto& c : columns) cols += (cols.empty() ? "" : ", ") + c.name;
  return "SELECT " + cols + " FROM " + name + tail;
}

int TableSchema::Index(const std::string& column) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].name == column) return static_cast<int>(i);
  }
  throw std::logic_error("table " + name + " has no column " + column);
}

const TableSchema& MetaTable() {
  static const TableSchema t{"meta", {{"key", "TEXT PRIMARY KEY"}, {"value", "TEXT"}}};
  return t;
}

const TableSchema& TopicsTable() {
  static const TableSchema t{"topics",
                             {{"topic", "TEXT PRIMARY KEY"},
                              {"table_name", "TEXT"},
                              {"type_name", "TEXT"},
                              {"idl", "TEXT"}}};
  return t;
}

const TableSchema& ComponentStatusTable() {
  static const TableSchema t{"component_status",
                             {{"receive_system_ns", "INTEGER"},
                              {"component", "TEXT"},
                              {"host", "TEXT"},
                              {"pid", "INTEGER"},
                              {"state", "TEXT"},
                              {"publish_system_ns", "INTEGER"},
                              {"samples_published", "INTEGER"},
                              {"offered_deadline_missed", "INTEGER"},
                              {"cpu_time_s", "REAL"},
                              {"inputs", "TEXT"},
                              {"scenario_digest", "TEXT"},
                              {"figures", "TEXT"},
                              {"outputs", "TEXT"}}};
  return t;
}

const TableSchema& RefusedTable() {
  static const TableSchema t{"refused",
                             {{"receive_system_ns", "INTEGER"},
                              {"table_name", "TEXT"},
                              {"seq", "INTEGER"},
                              {"reason", "TEXT"},
                              {"detail", "TEXT"}}};
  return t;
}

const TableSchema& FaultEventTable() {
  static const TableSchema t{"fault_event",
                             {{"receive_system_ns", "INTEGER"},
                              {"publish_system_ns", "INTEGER"},
                              {"idx", "INTEGER"},
                              {"kind", "TEXT"},
                              {"target", "TEXT"},
                              {"topic", "TEXT"},
                              {"field", "TEXT"},
                              {"at_s", "REAL"},
                              {"duration_s", "REAL"},
                              {"run_time_s", "REAL"},
                              {"detail", "TEXT"}}};
  return t;
}

const TableSchema& TouchdownTable() {
  static const TableSchema t{"touchdown",
                             {{"receive_system_ns", "INTEGER"},
                              {"publish_system_ns", "INTEGER"},
                              {"seq", "INTEGER"},
                              {"sim_time_s", "REAL"},
                              {"sink_speed_mps", "REAL"},
                              {"miss_distance_m", "REAL"},
                              {"deck_roll_rad", "REAL"},
                              {"deck_pitch_rad", "REAL"},
                              {"deck_heave_rate_mps", "REAL"},
                              {"roll_rad", "REAL"},
                              {"pitch_rad", "REAL"},
                              {"within_limits", "INTEGER"},
                              {"outside", "TEXT"}}};
  return t;
}

const std::vector<Column>& StampColumns() {
  static const std::vector<Column> c = {{"seq", "INTEGER"},
                                        {"sim_time_s", "REAL"},
                                        {"publish_system_ns", "INTEGER"},
                                        {"publish_steady_ns", "INTEGER"},
                                        {"receive_system_ns", "INTEGER"},
                                        {"receive_steady_ns", "INTEGER"}};
  return c;
}

const std::vector<std::string>& StepTableNames() {
  static const std::vector<std::string> t = {
      VesselStateCodec().table,    VesselTruthCodec().table,         QuadrotorStateCodec().table,
      QuadrotorTruthCodec().table, DisturbanceEstimateCodec().table, ControlCommandCodec().table,
      LandingStatusCodec().table};
  return t;
}

bool IsStepTable(const std::string& table) {
  const auto& t = StepTableNames();
  return std::find(t.begin(), t.end(), table) != t.end();
}

bool IsKnownTable(const std::string& table) {
  return table == ComponentStatusTable().name || table == FaultEventTable().name ||
         table == TouchdownTable().name || table == RefusedTable().name || IsStepTable(table);
}

std::vector<std::string> StepFieldNames(const std::string& table) {
  auto names = [](const auto& codec) {
    std::vector<std::string> out;
    for (const auto& f : codec.fields) out.push_back(f.name);
    return out;
  };
  if (table == VesselStateCodec().table) return names(VesselStateCodec());
  if (table == VesselTruthCodec().table) return names(VesselTruthCodec());
  if (table == QuadrotorStateCodec().table) return names(QuadrotorStateCodec());
  if (table == QuadrotorTruthCodec().table) return names(QuadrotorTruthCodec());
  if (table == DisturbanceEstimateCodec().table) return names(DisturbanceEstimateCodec());
  if (table == ControlCommandCodec().table) return names(ControlCommandCodec());
  return names(LandingStatusCodec());
}

bool HasTable(Database& db, const std::string& name) {
  Statement has(db, "SELECT name FROM sqlite_master WHERE type = 'table' AND name = ?");
  has.Bind(1, name);
  return has.Step();
}

bool HasColumn(Database& db, const std::string& table, const std::string& column) {
  Statement s(db, "SELECT 1 FROM pragma_table_info(?) WHERE name = ?");
  s.Bind(1, table);
  s.Bind(2, column);
  return s.Step();
}

}  // namespace shipland::recording
