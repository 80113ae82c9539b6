#include "shipland/recording/reader.hpp"
#include "shipland/recording/schema.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "shipland/dds/endpoints_common.hpp"
#include "shipland/recording/codecs.hpp"
#include "shipland/recording/database.hpp"
#include "shipland/recording/recording.hpp"

namespace shipland::recording {

RecordingReader::RecordingReader(const std::string& path) : path_(path) {
  if (!std::filesystem::exists(path)) throw RecordingError(path + ": no such file");
  db_ = std::make_unique<Database>(path, false);
  Statement s(*db_, "SELECT name FROM sqlite_master WHERE type = 'table' AND name = 'meta'");
  if (!s.Step()) throw RecordingError(path + ": not a shipland recording (no table meta)");
}

RecordingReader::~RecordingReader() = default;

std::optional<std::string> RecordingReader::FindMeta(const std::string& key) const {
  Statement s(*db_, "SELECT value FROM meta WHERE key = ?");
  s.Bind(1, key);
  if (!s.Step()) return std::nullopt;
  return s.Text(0);
}

std::string RecordingReader::Meta(const std::string& key) const {
  auto v = FindMeta(key);
  if (!v) throw RecordingError(path_ + ": not a shipland recording (no meta '" + key + "')");
  return *v;
}

config::ScenarioConfig RecordingReader::Scenario() const {
  return config::LoadScenarioText(Meta("scenario_yaml"), Meta("scenario_file") + " (as recorded)");
}

std::vector<TopicTable> RecordingReader::Topics() const {
  Statement s(*db_, "SELECT topic, table_name, type_name FROM topics ORDER BY table_name");
  std::vector<TopicTable> out;
  while (s.Step()) out.push_back(TopicTable{s.Text(0), s.Text(1), s.Text(2)});
  return out;
}

std::map<std::string, std::int64_t> RecordingReader::CountSamples() const {
  std::map<std::string, std::int64_t> counts;
  for (const auto& t : Topics()) {
    if (!IsStepTable(t.table)) continue;
    Statement n(*db_, "SELECT COUNT(*) FROM " + t.table);
    n.Step();
    counts[t.table] = n.Int(0);
  }
  return counts;
}

template <typename Sample>
std::map<std::int64_t, Sample> RecordingReader::Samples(
    std::map<std::int64_t, Timing>* timings) const {
  const Codec<Sample>& codec = CodecFor(static_cast<const Sample*>(nullptr));
  TableSchema schema = StepTable(codec);
  schema.columns.pop_back();  // refused_as: the sample as it was received
  {
    // A field an older shipland did not record (the deck's attitude) reads as 0.
    std::set<std::string> stored;
    Statement info(*db_, "PRAGMA table_info(" + schema.name + ")");
    while (info.Step()) stored.insert(info.Text(1));
    for (auto& c : schema.columns) {
      if (!stored.empty() && stored.count(c.name) == 0) c.name = "0.0";
    }
  }
  Statement s(*db_, schema.Select(" ORDER BY receive_steady_ns"));
  std::map<std::int64_t, Sample> out;
  while (s.Step()) {
    const std::int64_t seq = s.Int(0);
    if (seq < 0 || seq > kMaxSeq || out.count(seq)) continue;  // not a step of any run
    Sample m;
    m.stamp().seq(static_cast<std::uint64_t>(seq));
    m.stamp().sim_time_s(s.Double(1));
    m.stamp().publish_system_ns(s.Int(2));
    m.stamp().publish_steady_ns(s.Int(3));
    for (std::size_t i = 0; i < codec.fields.size(); ++i) {
      codec.fields[i].set(m, s.Double(static_cast<int>(kStampColumns + i)));
    }
    if (timings != nullptr) (*timings)[seq] = Timing{s.Int(2), s.Int(3), s.Int(4), s.Int(5)};
    out.emplace(seq, std::move(m));
  }
  return out;
}

template std::map<std::int64_t, msg::VesselState> RecordingReader::Samples(
    std::map<std::int64_t, Timing>*) const;
template std::map<std::int64_t, msg::VesselTruth> RecordingReader::Samples(
    std::map<std::int64_t, Timing>*) const;
template std::map<std::int64_t, msg::QuadrotorState> RecordingReader::Samples(
    std::map<std::int64_t, Timing>*) const;
template std::map<std::int64_t, msg::QuadrotorTruth> RecordingReader::Samples(
    std::map<std::int64_t, Timing>*) const;
template std::map<std::int64_t, msg::DisturbanceEstimate> RecordingReader::Samples(
    std::map<std::int64_t, Timing>*) const;
template std::map<std::int64_t, msg::ControlCommand> RecordingReader::Samples(
    std::map<std::int64_t, Timing>*) const;
template std::map<std::int64_t, msg::LandingStatus> RecordingReader::Samples(
    std::map<std::int64_t, Timing>*) const;

std::vector<StatusRow> RecordingReader::ComponentStatuses() const {
  // Every column there is, by name: a recording of an older shipland may lack some.
  Statement s(*db_, "SELECT * FROM " + ComponentStatusTable().name + " ORDER BY publish_system_ns");
  std::map<std::string, int> col;
  for (int i = 0; i < s.Columns(); ++i) col[s.ColumnName(i)] = i;
  auto text = [&](const char* name) {
    const auto it = col.find(name);
    return it == col.end() || s.IsNull(it->second) ? std::string() : s.Text(it->second);
  };
  auto integer = [&](const char* name) {
    const auto it = col.find(name);
    return it == col.end() || s.IsNull(it->second) ? std::int64_t{0} : s.Int(it->second);
  };
  std::vector<StatusRow> out;
  while (s.Step()) {
    StatusRow r;
    r.receive_system_ns = integer("receive_system_ns");
    r.component = text("component");
    r.host = text("host");
    r.pid = integer("pid");
    r.state = text("state");
    r.publish_system_ns = integer("publish_system_ns");
    r.samples_published = integer("samples_published");
    r.offered_deadline_missed = integer("offered_deadline_missed");
    const auto cpu = col.find("cpu_time_s");
    r.cpu_time_s = cpu == col.end() ? 0.0 : s.Double(cpu->second);
    r.scenario_digest = text("scenario_digest");
    // The JSON columns as the recorder wrote them; anything else is refused, not trusted.
    try {
      const std::string inputs = text("inputs");
      r.inputs = inputs.empty() ? nlohmann::json::array() : nlohmann::json::parse(inputs);
      const std::string figures = text("figures");
      if (!figures.empty())
        r.figures = nlohmann::json::parse(figures).get<std::map<std::string, double>>();
      const std::string outputs = text("outputs");
      if (!outputs.empty()) r.outputs = nlohmann::json::parse(outputs);
      if (!r.inputs.is_array() || !r.outputs.is_array()) {
        throw RecordingError("inputs and outputs must be JSON lists");
      }
      for (const auto& o : r.outputs) {
        if (!o.is_object() || !o.value("topic", nlohmann::json("")).is_string() ||
            !o.value("published", nlohmann::json(0)).is_number_integer() ||
            !o.value("last_seq", nlohmann::json(0)).is_number_integer()) {
          throw RecordingError("an output is not {topic, published, last_seq}");
        }
      }
    } catch (const std::exception& e) {
      throw RecordingError(path_ + ": component_status row " + std::to_string(out.size() + 1) +
                           " of " + r.component + ": not as the recorder writes it: " + e.what());
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<FaultRow> RecordingReader::FaultEvents() const {
  std::vector<FaultRow> out;
  Statement has(*db_,
                "SELECT name FROM sqlite_master WHERE type = 'table' AND name = 'fault_event'");
  if (!has.Step()) return out;
  const TableSchema& t = FaultEventTable();
  Statement s(*db_, t.Select(" ORDER BY rowid"));
  auto text = [&](const char* c) {
    const int i = t.Index(c);
    return s.IsNull(i) ? std::string() : s.Text(i);
  };
  while (s.Step()) {
    FaultRow r;
    r.publish_system_ns = s.Int(t.Index("publish_system_ns"));
    r.index = s.Int(t.Index("idx"));
    r.kind = text("kind");
    r.target = text("target");
    r.topic = text("topic");
    r.field = text("field");
    r.at_s = s.Double(t.Index("at_s"));
    r.duration_s = s.Double(t.Index("duration_s"));
    r.run_time_s = s.Double(t.Index("run_time_s"));
    r.detail = text("detail");
    out.push_back(std::move(r));
  }
  return out;
}

namespace {
std::string FormatTime(double t_s) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.3f", t_s);
  return b;
}
}  // namespace

std::optional<sim::TouchdownSample> FirstTouchdown(const std::string& recording,
                                                   std::vector<std::string>* unmatched) {
  const RecordingReader reader(recording);
  const auto rows = reader.Touchdowns();
  const std::optional<std::int64_t> on_deck = reader.FirstOnDeckSeq();
  const TouchdownRow* found = nullptr;
  for (const TouchdownRow& r : rows) {
    if (found == nullptr && on_deck && r.seq == *on_deck) {
      found = &r;
    } else if (unmatched != nullptr) {
      unmatched->push_back("a Touchdown at seq " + std::to_string(r.seq) +
                           " (t = " + FormatTime(r.sim_time_s) +
                           " s) that the plant's states do not bear out (" +
                           (on_deck ? "on the deck from seq " + std::to_string(*on_deck)
                                    : std::string("never on the deck")) +
                           "): not taken");
    }
  }
  if (found == nullptr) return std::nullopt;
  const TouchdownRow& r = *found;
  sim::TouchdownSample t;
  t.k = r.seq;
  t.t_s = r.sim_time_s;
  t.sink_speed_mps = r.sink_speed_mps;
  t.miss_distance_m = r.miss_distance_m;
  t.deck_roll_rad = r.deck_roll_rad;
  t.deck_pitch_rad = r.deck_pitch_rad;
  t.deck_heave_rate_mps = r.deck_heave_rate_mps;
  t.roll_rad = r.roll_rad;
  t.pitch_rad = r.pitch_rad;
  t.outside = r.within_limits ? std::string() : (r.outside.empty() ? "outside" : r.outside);
  return t;
}

std::optional<std::int64_t> RecordingReader::FirstOnDeckSeq() const {
  if (!HasColumn(*db_, "quadrotor_state", "on_deck")) return std::nullopt;
  const bool marked = HasColumn(*db_, "quadrotor_state", "refused_as");
  Statement s(*db_, std::string("SELECT MIN(seq) FROM quadrotor_state WHERE on_deck = 1") +
                        (marked ? " AND refused_as IS NULL" : ""));
  if (!s.Step() || s.IsNull(0)) return std::nullopt;
  return s.Int(0);
}

std::vector<TouchdownRow> RecordingReader::Touchdowns() const {
  std::vector<TouchdownRow> out;
  Statement has(*db_, "SELECT name FROM sqlite_master WHERE type = 'table' AND name = 'touchdown'");
  if (!has.Step()) return out;
  const TableSchema& t = TouchdownTable();
  Statement s(*db_, t.Select(" ORDER BY rowid"));
  while (s.Step()) {
    TouchdownRow r;
    const auto real = [&](const char* c) { return s.Double(t.Index(c)); };
    r.seq = s.Int(t.Index("seq"));
    r.sim_time_s = real("sim_time_s");
    r.sink_speed_mps = real("sink_speed_mps");
    r.miss_distance_m = real("miss_distance_m");
    r.deck_roll_rad = real("deck_roll_rad");
    r.deck_pitch_rad = real("deck_pitch_rad");
    r.deck_heave_rate_mps = real("deck_heave_rate_mps");
    r.roll_rad = real("roll_rad");
    r.pitch_rad = real("pitch_rad");
    r.within_limits = s.Int(t.Index("within_limits")) != 0;
    const int o = t.Index("outside");
    r.outside = s.IsNull(o) ? std::string() : s.Text(o);
    out.push_back(std::move(r));
  }
  return out;
}

bool RecordingReader::Closed() const {
  return FindMeta("closed_system_ns").has_value();
}

std::vector<nlohmann::json> RecordingReader::EventRows(const std::string& table) const {
  const TableSchema* schema = nullptr;
  for (const TableSchema* t :
       {&ComponentStatusTable(), &FaultEventTable(), &TouchdownTable(), &RefusedTable()}) {
    if (t->name == table) schema = t;
  }
  if (schema == nullptr) {
    throw RecordingError(path_ + ": '" + table + "' is not an event table of the recording");
  }
  std::vector<nlohmann::json> out;
  if (!HasTable(*db_, table)) return out;
  Statement s(*db_, "SELECT * FROM " + table + " ORDER BY receive_system_ns");
  while (s.Step()) {
    nlohmann::json row = nlohmann::json::object();
    for (int i = 0; i < s.Columns(); ++i) {
      const std::string name = s.ColumnName(i);
      if (s.IsNull(i)) {
        row[name] = nullptr;
      } else if (s.IsInteger(i)) {
        row[name] = s.Int(i);
      } else if (!s.IsText(i)) {
        row[name] = s.Double(i);
      } else if (table == ComponentStatusTable().name &&
                 (name == "inputs" || name == "outputs" || name == "figures")) {
        row[name] = nlohmann::json::parse(s.Text(i), nullptr, false);  // discarded if not JSON
        if (row[name].is_discarded()) row[name] = s.Text(i);
      } else {
        row[name] = s.Text(i);
      }
    }
    out.push_back(std::move(row));
  }
  return out;
}

std::vector<std::string> RecordingReader::ExportableTables() const {
  std::vector<std::string> out;
  for (const auto& t : Topics()) {
    if (IsKnownTable(t.table)) out.push_back(t.table);
  }
  out.emplace_back("component_status");
  if (HasTable(*db_, "refused")) out.emplace_back("refused");
  if (HasTable(*db_, "fault_event")) out.emplace_back("fault_event");
  return out;
}

void RecordingReader::WriteTableCsv(const std::string& table, const std::string& path) const {
  if (!IsKnownTable(table)) {
    throw RecordingError(path_ + ": '" + table + "' is not a table of the recording schema");
  }
  std::ofstream out(path);
  if (!out) throw RecordingError(path + ": cannot create");
  Statement s(*db_, "SELECT * FROM " + table + " ORDER BY rowid");
  const int n = s.Columns();
  for (int i = 0; i < n; ++i) out << (i ? "," : "") << s.ColumnName(i);
  out << '\n';
  char buf[32];
  while (s.Step()) {
    for (int i = 0; i < n; ++i) {
      if (i) out << ',';
      if (s.IsNull(i)) {
        out << "nan";  // SQLite keeps a NaN as NULL
      } else if (s.IsInteger(i)) {
        out << s.Int(i);
      } else if (s.IsText(i)) {
        const std::string t = s.Text(i);
        if (t.find_first_of(",\"\n") == std::string::npos) {
          out << t;
        } else {  // quoted, with quotes doubled
          out << '"';
          for (const char c : t) out << (c == '"' ? "\"\"" : std::string(1, c));
          out << '"';
        }
      } else {
        const auto r = std::to_chars(buf, buf + sizeof(buf), s.Double(i));
        out.write(buf, r.ptr - buf);
      }
    }
    out << '\n';
  }
  if (!out) throw RecordingError(path + ": write failed");
}

}  // namespace shipland::recording
