#include "store.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "shipland/dds/conversions.hpp"
#include "shipland/recording/schema.hpp"

namespace shipland::recording {

void StoreMeta(Database& db, const std::vector<std::pair<std::string, std::string>>& rows) {
  Statement meta(db, "INSERT OR REPLACE INTO " + MetaTable().name + " VALUES(?, ?)");
  for (const auto& [k, v] : rows) {
    meta.Bind(1, k);
    meta.Bind(2, v);
    meta.Step();
    meta.Reset();
  }
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string ProcessName(const msg::ComponentStatus& s) {
  return sim::topology::InstanceName(s.component_name().to_string(), s.instance());
}

std::string InputsJson(const msg::ComponentStatus& s) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& in : s.inputs()) {
    // This status period's histograms (buckets of dds/latency_histogram.hpp) and maxima.
    inputs.push_back({{"topic", in.topic().to_string()},
                      {"heard", in.heard()},
                      {"received", in.received()},
                      {"last_seq", in.last_seq()},
                      {"deadline_missed", in.deadline_missed()},
                      {"samples_lost", in.samples_lost()},
                      {"liveliness_changes", in.liveliness_changes()},
                      {"used", in.used()},
                      {"latency_hist", in.latency_hist()},
                      {"latency_max_us", in.latency_max_us()},
                      {"latency_cross_host", in.latency_cross_host()},
                      {"age_hist", in.age_hist()},
                      {"age_max_us", in.age_max_us()},
                      {"age_cross_host", in.age_cross_host()},
                      {"refused", in.refused()},
                      {"last_refusal", in.last_refusal().to_string()},
                      {"source_instance", in.source_instance()},
                      {"failovers", in.failovers()},
                      {"last_failover_seq", in.last_failover_seq()},
                      {"last_failover_from_seq", in.last_failover_from_seq()}});
  }
  return inputs.dump(-1, ' ', false, kReplaceBadUtf8);
}

std::string OutputsJson(const msg::ComponentStatus& s) {
  nlohmann::json outputs = nlohmann::json::array();
  for (const auto& o : s.outputs()) {
    outputs.push_back({{"topic", o.topic().to_string()},
                       {"published", o.published()},
                       {"last_seq", o.last_seq()}});
  }
  return outputs.dump(-1, ' ', false, kReplaceBadUtf8);
}

std::string FiguresJson(const msg::ComponentStatus& s) {
  nlohmann::json figures = nlohmann::json::object();
  for (const auto& f : s.figures()) figures[f.name().to_string()] = f.value();
  return figures.dump(-1, ' ', false, kReplaceBadUtf8);
}

void CountRefusals(std::vector<StoredTable>& tables, const std::vector<PendingRefusal>& refusals) {
  for (const auto& r : refusals) {
    StoredTable& t = tables[static_cast<std::size_t>(r.table)];
    ++t.refused[static_cast<int>(r.reason)];
    t.last_refusal = std::string(dds::ToString(r.reason)) + ": " + r.detail;
  }
}

void StoreRefusals(Database& db, const std::vector<StoredTable>& tables,
                   const std::vector<PendingRefusal>& refusals) {
  if (!refusals.empty()) {
    Statement s(db, RefusedTable().Insert());
    for (const auto& r : refusals) {
      const StoredTable& t = tables[static_cast<std::size_t>(r.table)];
      s.Bind(1, r.receive_system_ns);
      s.Bind(2, t.name);
      s.Bind(3, r.seq);
      s.Bind(4, std::string(dds::ToString(r.reason)));
      s.Bind(5, r.detail);
      s.Step();
      s.Reset();
    }
  }
}

void StoreFaults(Database& db,
                 const std::vector<std::pair<msg::FaultEvent, std::int64_t>>& faults) {
  if (!faults.empty()) {
    Statement s(db, FaultEventTable().Insert());
    for (const auto& [f, received] : faults) {
      s.Bind(1, received);
      s.Bind(2, static_cast<std::int64_t>(f.publish_system_ns()));
      s.Bind(3, static_cast<std::int64_t>(f.index()));
      s.Bind(4, f.kind().to_string());
      s.Bind(5, f.target().to_string());
      s.Bind(6, f.topic().to_string());
      s.Bind(7, f.field().to_string());
      s.Bind(8, f.at_s());
      s.Bind(9, f.duration_s());
      s.Bind(10, f.run_time_s());
      s.Bind(11, f.detail().to_string());
      s.Step();
      s.Reset();
    }
  }
}

void StoreTouchdowns(Database& db,
                     const std::vector<std::pair<msg::Touchdown, std::int64_t>>& touchdowns) {
  if (touchdowns.empty()) return;
  Statement s(db, TouchdownTable().Insert());
  for (const auto& [t, received] : touchdowns) {
    int i = 0;
    s.Bind(++i, received);
    s.Bind(++i, static_cast<std::int64_t>(t.publish_system_ns()));
    s.Bind(++i, static_cast<std::int64_t>(t.seq()));
    for (const double v :
         {t.sim_time_s(), t.sink_speed_mps(), t.miss_distance_m(), t.deck_roll_rad(),
          t.deck_pitch_rad(), t.deck_heave_rate_mps(), t.roll_rad(), t.pitch_rad()}) {
      s.Bind(++i, v);
    }
    s.Bind(++i, static_cast<std::int64_t>(t.within_limits() ? 1 : 0));
    s.Bind(++i, t.outside().to_string());
    s.Step();
    s.Reset();
  }
}

void StoreRows(std::vector<StoredTable>& tables, const std::vector<PendingRow>& rows) {
  for (const auto& r : rows) {
    StoredTable& t = tables[static_cast<std::size_t>(r.table)];
    Statement& s = *t.insert;
    s.Bind(1, r.seq);
    s.Bind(2, r.sim_time_s);
    s.Bind(3, r.publish_system_ns);
    s.Bind(4, r.publish_steady_ns);
    s.Bind(5, r.receive_system_ns);
    s.Bind(6, r.receive_steady_ns);
    for (std::size_t i = 0; i < r.values.size(); ++i) s.Bind(static_cast<int>(7 + i), r.values[i]);
    if (!r.refused_as.empty()) s.Bind(static_cast<int>(7 + r.values.size()), r.refused_as);
    s.Step();  // else NULL
    s.Reset();
  }
}

void CountRows(std::vector<StoredTable>& tables, const std::vector<PendingRow>& rows) {
  for (const auto& r : rows) {
    StoredTable& t = tables[static_cast<std::size_t>(r.table)];
    if (!r.refused_as.empty()) ++t.invalid;
    ++t.count;
    t.max_seq = std::max(t.max_seq, r.seq);
    // The step gate keeps seqs inside 0 ... the horizon.
    if (r.seq >= 0 && r.seq < static_cast<std::int64_t>(t.seen.size()) &&
        !t.seen[static_cast<std::size_t>(r.seq)]) {
      t.seen[static_cast<std::size_t>(r.seq)] = true;
      ++t.distinct;
    }
  }
}

void LogEvents(const std::vector<std::pair<msg::FaultEvent, std::int64_t>>& faults,
               const std::vector<std::pair<msg::Touchdown, std::int64_t>>& touchdowns,
               const std::vector<PendingStatus>& statuses, std::set<std::string>& stopped) {
  for (const auto& [f, received] : faults) {
    spdlog::info("fault {}: {} {} at run time {:.3f} s: {}", f.index(), f.kind().to_string(),
                 f.target().to_string() + f.topic().to_string(), f.run_time_s(),
                 f.detail().to_string());
  }
  for (const auto& [t, received] : touchdowns) {
    spdlog::info("touchdown at t = {:.3f} s: sink {:.3f} m/s, miss {:.3f} m", t.sim_time_s(),
                 t.sink_speed_mps(), t.miss_distance_m());
  }
  for (const auto& p : statuses) {
    if (p.status.state() == msg::STOPPED) stopped.insert(ProcessName(p.status));
  }
}

nlohmann::json StatusJson(const PendingStatus& p) {
  auto parsed = [](const std::string& text) { return nlohmann::json::parse(text); };
  const auto& s = p.status;
  return {{"receive_system_ns", p.receive_system_ns},
          {"component", ProcessName(s)},
          {"host", s.host().to_string()},
          {"pid", static_cast<std::int64_t>(s.pid())},
          {"state", dds::ComponentStateName(s.state())},
          {"publish_system_ns", s.publish_system_ns()},
          {"samples_published", static_cast<std::int64_t>(s.samples_published())},
          {"offered_deadline_missed", static_cast<std::int64_t>(s.offered_deadline_missed())},
          {"cpu_time_s", s.cpu_time_s()},
          {"inputs", parsed(InputsJson(s))},
          {"scenario_digest", s.scenario_digest().to_string()},
          {"figures", parsed(FiguresJson(s))},
          {"outputs", parsed(OutputsJson(s))}};
}

nlohmann::json FaultJson(const msg::FaultEvent& f, std::int64_t received) {
  return {{"receive_system_ns", received},
          {"publish_system_ns", static_cast<std::int64_t>(f.publish_system_ns())},
          {"idx", static_cast<std::int64_t>(f.index())},
          {"kind", f.kind().to_string()},
          {"target", f.target().to_string()},
          {"topic", f.topic().to_string()},
          {"field", f.field().to_string()},
          {"at_s", f.at_s()},
          {"duration_s", f.duration_s()},
          {"run_time_s", f.run_time_s()},
          {"detail", f.detail().to_string()}};
}

nlohmann::json TouchdownJson(const msg::Touchdown& t, std::int64_t received) {
  return {{"receive_system_ns", received},
          {"publish_system_ns", static_cast<std::int64_t>(t.publish_system_ns())},
          {"seq", static_cast<std::int64_t>(t.seq())},
          {"sim_time_s", t.sim_time_s()},
          {"sink_speed_mps", t.sink_speed_mps()},
          {"miss_distance_m", t.miss_distance_m()},
          {"deck_roll_rad", t.deck_roll_rad()},
          {"deck_pitch_rad", t.deck_pitch_rad()},
          {"deck_heave_rate_mps", t.deck_heave_rate_mps()},
          {"roll_rad", t.roll_rad()},
          {"pitch_rad", t.pitch_rad()},
          {"within_limits", t.within_limits() ? 1 : 0},
          {"outside", t.outside().to_string()}};
}

nlohmann::json RefusalJson(const StoredTable& t, const PendingRefusal& r) {
  return {{"receive_system_ns", r.receive_system_ns},
          {"table_name", t.name},
          {"seq", r.seq},
          {"reason", std::string(dds::ToString(r.reason))},
          {"detail", r.detail}};
}

void StoreStatuses(Database& db, const std::vector<PendingStatus>& statuses) {
  if (!statuses.empty()) {
    Statement s(db, ComponentStatusTable().Insert());
    for (const auto& p : statuses) {
      s.Bind(1, p.receive_system_ns);
      s.Bind(2, ProcessName(p.status));
      s.Bind(3, p.status.host().to_string());
      s.Bind(4, static_cast<std::int64_t>(p.status.pid()));
      s.Bind(5, dds::ComponentStateName(p.status.state()));
      s.Bind(6, p.status.publish_system_ns());
      s.Bind(7, static_cast<std::int64_t>(p.status.samples_published()));
      s.Bind(8, static_cast<std::int64_t>(p.status.offered_deadline_missed()));
      s.Bind(9, p.status.cpu_time_s());
      s.Bind(10, InputsJson(p.status));
      s.Bind(11, p.status.scenario_digest().to_string());
      s.Bind(12, FiguresJson(p.status));
      s.Bind(13, OutputsJson(p.status));
      s.Step();
      s.Reset();
    }
  }
}

// One input per recorded topic of a recorder's ComponentStatus: what is stored, and as
// samples_lost the seqs before the newest that are not (a gap: lost on the way, or never
// published; the writers' OutputStatus tells which).
void AddTableInputs(const std::vector<StoredTable>& tables, msg::ComponentStatus& s) {
  for (const auto& t : tables) {
    if (t.carried) continue;  // not a topic: its state's input says it
    msg::InputStatus i;
    i.topic(t.topic);
    i.heard(t.count > 0);
    i.received(static_cast<std::uint64_t>(t.count));
    i.last_seq(static_cast<std::uint64_t>(std::max<std::int64_t>(t.max_seq, 0)));
    i.samples_lost(static_cast<std::uint32_t>(std::max<std::int64_t>(t.Missing(), 0)));
    for (int k = 0; k < dds::kRefusalReasons; ++k) i.refused()[k] = t.refused[k];
    i.last_refusal(t.last_refusal.substr(0, dds::kLastRefusalChars));
    s.inputs().push_back(i);
  }
}

std::string StandbyText(const sim::StandbySettings& s) {
  std::string out;
  for (const auto& c : s.components) out += (out.empty() ? "" : ",") + c;
  return out;
}

}  // namespace shipland::recording
