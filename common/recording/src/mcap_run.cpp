#include "mcap_run.hpp"

#include <filesystem>

#include "shipland/recording/codecs.hpp"
#include "shipland/recording/recording.hpp"
#include "shipland/recording/schema.hpp"
#include "shipland/sim/failsafe.hpp"
#include "shipland/sim/landing.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::recording {

extern const char* const kIdlText;

namespace {

namespace topology = shipland::sim::topology;

struct StepChannel {
  std::string table, topic, type_name;
};

const std::vector<StepChannel>& StepChannels() {
  static const std::vector<StepChannel> c = [] {
    std::vector<StepChannel> out;
    auto add = [&](const auto& codec) {
      out.push_back({codec.table, codec.topic, codec.type_name});
    };
    add(VesselStateCodec());
    add(VesselTruthCodec());
    add(QuadrotorStateCodec());
    add(QuadrotorTruthCodec());
    add(DisturbanceEstimateCodec());
    add(ControlCommandCodec());
    add(LandingStatusCodec());
    return out;
  }();
  return c;
}

std::string EventTopic(const std::string& channel) {
  if (channel == ComponentStatusTable().name) return topology::kComponentStatus;
  if (channel == FaultEventTable().name) return topology::kFaultEvent;
  if (channel == TouchdownTable().name) return topology::kTouchdown;
  return "shipland/" + channel;  // refused, mode_transition: the recorder's, not DDS topics
}

// A JSON Schema of an event table's rows (its columns), or of the mode transitions.
nlohmann::json EventSchema(const std::string& channel) {
  nlohmann::json props = nlohmann::json::object();
  if (channel == kModeTransitions) {
    props = {{"seq", {{"type", "integer"}}},
             {"sim_time_s", {{"type", "number"}}},
             {"kind", {{"type", "string"}, {"enum", {"flight_mode", "landing_phase"}}}},
             {"from", {{"type", "string"}}},
             {"to", {{"type", "string"}}}};
  } else {
    const TableSchema* table = nullptr;
    for (const TableSchema* t :
         {&ComponentStatusTable(), &FaultEventTable(), &TouchdownTable(), &RefusedTable()}) {
      if (t->name == channel) table = t;
    }
    for (const auto& c : table->columns) {
      std::string type = c.type.rfind("INTEGER", 0) == 0 ? "integer"
                         : c.type.rfind("REAL", 0) == 0  ? "number"
                                                         : "string";
      if (c.name == "inputs" || c.name == "outputs") type = "array";
      if (c.name == "figures") type = "object";
      props[c.name] = {{"type", {type, "null"}}};
    }
  }
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", "shipland " + channel},
          {"type", "object"},
          {"properties", props}};
}

std::string Name(std::uint8_t v, bool phase) {
  if (phase) {
    return v < sim::kLandingPhases ? sim::ToString(static_cast<sim::LandingPhase>(v))
                                   : "unknown(" + std::to_string(v) + ")";
  }
  return v <= static_cast<std::uint8_t>(sim::FlightMode::kAbort)
             ? sim::ToString(static_cast<sim::FlightMode>(v))
             : "unknown(" + std::to_string(v) + ")";
}

std::uint64_t Ns(std::int64_t t) {
  return t < 0 ? 0 : static_cast<std::uint64_t>(t);
}

}  // namespace

const std::vector<std::string>& EventChannels() {
  static const std::vector<std::string> c = {ComponentStatusTable().name, FaultEventTable().name,
                                             RefusedTable().name, TouchdownTable().name,
                                             kModeTransitions};
  return c;
}

McapRun::McapRun(const std::string& path, const mcap::WriterOptions& options,
                 const std::map<std::string, std::string>& meta)
    : writer_(path, options) {
  std::map<std::string, std::uint16_t> schemas;
  for (const auto& c : StepChannels()) {
    auto& schema = schemas[c.type_name];
    if (schema == 0) schema = writer_.AddSchema(c.type_name, "omgidl", kIdlText);
    channels_[c.table] =
        writer_.AddChannel(schema, c.topic, "cdr", {{"table", c.table}, {"type", c.type_name}});
    topics_[channels_[c.table]] = c.topic;
  }
  for (const auto& e : EventChannels()) {
    const std::uint16_t schema =
        writer_.AddSchema("shipland/" + e, "jsonschema", EventSchema(e).dump());
    channels_[e] = writer_.AddChannel(schema, EventTopic(e), "json", {{"table", e}});
    topics_[channels_[e]] = EventTopic(e);
  }
  writer_.AddMetadata("shipland", meta);
}

void McapRun::Step(const std::string& table, std::uint64_t seq, std::int64_t log_ns,
                   std::int64_t publish_ns, const std::vector<std::uint8_t>& cdr) {
  writer_.Write(channels_.at(table), static_cast<std::uint32_t>(seq), Ns(log_ns), Ns(publish_ns),
                cdr.data(), cdr.size());
}

void McapRun::Event(const std::string& channel, const nlohmann::json& row, std::int64_t log_ns,
                    std::int64_t publish_ns) {
  const std::string text = row.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  writer_.Write(channels_.at(channel), sequence_[channel]++, Ns(log_ns), Ns(publish_ns),
                text.data(), text.size());
}

void McapRun::Transitions(const msg::LandingStatus& s, std::int64_t log_ns) {
  auto change = [&](std::optional<std::uint8_t>& last, std::uint8_t now, bool phase) {
    if (last && *last != now) {
      Event(kModeTransitions,
            {{"seq", s.stamp().seq()},
             {"sim_time_s", s.stamp().sim_time_s()},
             {"kind", phase ? "landing_phase" : "flight_mode"},
             {"from", Name(*last, phase)},
             {"to", Name(now, phase)}},
            log_ns, s.stamp().publish_system_ns());
    }
    last = now;
  };
  change(flight_mode_, s.flight_mode(), false);
  change(landing_phase_, s.landing_phase(), true);
}

std::map<std::string, std::uint64_t> McapRun::Counts() const {
  std::map<std::string, std::uint64_t> out;
  for (const auto& [id, n] : writer_.stats().per_channel) out[topics_.at(id)] = n;
  return out;
}

void WriteTaken(McapRun& run, const std::vector<StoredTable>& tables,
                const std::vector<PendingRow>& rows, const std::vector<PendingStatus>& statuses,
                const std::vector<std::pair<msg::FaultEvent, std::int64_t>>& faults,
                const std::vector<PendingRefusal>& refusals,
                const std::vector<std::pair<msg::Touchdown, std::int64_t>>& touchdowns) {
  const auto& status_codec = LandingStatusCodec();
  for (const auto& r : rows) {
    const StoredTable& t = tables[static_cast<std::size_t>(r.table)];
    run.Step(t.name, static_cast<std::uint64_t>(r.seq), r.receive_system_ns, r.publish_system_ns,
             r.cdr);
    if (t.name == status_codec.table) {
      msg::LandingStatus s;  // its flight mode and phase, from the row's values
      s.stamp().seq(static_cast<std::uint64_t>(r.seq));
      s.stamp().sim_time_s(r.sim_time_s);
      s.stamp().publish_system_ns(r.publish_system_ns);
      for (std::size_t i = 0; i < status_codec.fields.size(); ++i) {
        status_codec.fields[i].set(s, r.values[i]);
      }
      run.Transitions(s, r.receive_system_ns);
    }
  }
  for (const auto& p : statuses) {
    run.Event(ComponentStatusTable().name, StatusJson(p), p.receive_system_ns,
              p.status.publish_system_ns());
  }
  for (const auto& [f, received] : faults) {
    run.Event(FaultEventTable().name, FaultJson(f, received), received,
              static_cast<std::int64_t>(f.publish_system_ns()));
  }
  for (const auto& r : refusals) {
    run.Event(RefusedTable().name, RefusalJson(tables[static_cast<std::size_t>(r.table)], r),
              r.receive_system_ns, r.receive_system_ns);
  }
  for (const auto& [t, received] : touchdowns) {
    run.Event(TouchdownTable().name, TouchdownJson(t, received), received,
              static_cast<std::int64_t>(t.publish_system_ns()));
  }
}

void CreateStore(const std::string& out, const std::string& format,
                 const std::vector<std::pair<std::string, std::string>>& meta,
                 std::unique_ptr<Database>& db, std::unique_ptr<McapRun>& mcap) {
  std::error_code ec;
  std::filesystem::remove(out, ec);
  if (format == "mcap") {
    mcap::WriterOptions w;
    w.library = std::string("shipland ") + SHIPLAND_VERSION_STRING;
    mcap = std::make_unique<McapRun>(out, w,
                                     std::map<std::string, std::string>(meta.begin(), meta.end()));
  } else if (format == "sqlite") {
    db = std::make_unique<Database>(out, true);
    db->Exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
    for (const TableSchema* t : {&MetaTable(), &TopicsTable(), &ComponentStatusTable(),
                                 &RefusedTable(), &FaultEventTable(), &TouchdownTable()}) {
      db->Exec(t->Create());
    }
    StoreMeta(*db, meta);
  } else {
    throw RecordingError("recorder format '" + format + "': allowed are sqlite, mcap");
  }
}

}  // namespace shipland::recording
