// Reading a recording: the one API over its schema (the tables that recording.hpp describes),
// for the export, the vessel replay, the bench and the tests. Nothing outside the recording
// library writes SQL against a recording.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ShiplandTypes.h"
#include "shipland/config/scenario_config.hpp"

namespace shipland::recording {

class Database;

// One row of `topics`: a per-step topic and the table that holds it.
struct TopicTable {
  std::string topic;
  std::string table;
  std::string type_name;
};

// One row of `component_status`, as the component (or the recorder) published it.
struct StatusRow {
  std::int64_t receive_system_ns = 0;
  std::string component, host;
  std::int64_t pid = 0;
  std::string state;  // starting, running, degraded, stopped
  std::int64_t publish_system_ns = 0;
  std::int64_t samples_published = 0;
  std::int64_t offered_deadline_missed = 0;
  double cpu_time_s = 0.0;
  nlohmann::json inputs = nlohmann::json::array();  // per input: counters and histograms
  std::string scenario_digest;
  std::map<std::string, double> figures;
};

// One row of `fault_event`: a fault of the schedule as the launch applied it.
struct FaultRow {
  std::int64_t publish_system_ns = 0;
  std::int64_t index = 0;
  std::string kind, target, topic, field, detail;
  double at_s = 0.0, duration_s = 0.0, run_time_s = 0.0;
};

// Publish and receive times of one recorded sample.
struct Timing {
  std::int64_t publish_system_ns = 0, publish_steady_ns = 0;
  std::int64_t receive_system_ns = 0, receive_steady_ns = 0;
};

class RecordingReader {
 public:
  // Throws RecordingError for a missing file or one that is not a shipland recording.
  explicit RecordingReader(const std::string& path);
  ~RecordingReader();
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;

  const std::string& path() const { return path_; }
  // A value of `meta`; throws RecordingError naming the key where it is absent.
  std::string Meta(const std::string& key) const;
  std::optional<std::string> FindMeta(const std::string& key) const;
  // The scenario as recorded (its text is stored in the recording).
  config::ScenarioConfig Scenario() const;

  std::vector<TopicTable> Topics() const;
  // Samples per per-step table.
  std::map<std::string, std::int64_t> CountSamples() const;

  // Every sample of a per-step type by seq (the first received where a seq repeats), and
  // where timings is given, their publish and receive times.
  template <typename Sample>
  std::map<std::int64_t, Sample> Samples(std::map<std::int64_t, Timing>* timings = nullptr) const;

  // Every ComponentStatus, in publish order.
  std::vector<StatusRow> ComponentStatuses() const;
  // The faults applied, in the order applied (none for a recording made before faults were).
  std::vector<FaultRow> FaultEvents() const;

  // The tables that CSV export writes: every per-step table of `topics` and component_status.
  std::vector<std::string> ExportableTables() const;
  // One table as CSV (header row; integers as integers, reals in their shortest round-trip
  // form, text as text). table must be one of ExportableTables(): throws RecordingError
  // otherwise, so that no name from the file is ever used unchecked.
  void WriteTableCsv(const std::string& table, const std::string& csv_path) const;

 private:
  std::string path_;
  std::unique_ptr<Database> db_;
};

}  // namespace shipland::recording
