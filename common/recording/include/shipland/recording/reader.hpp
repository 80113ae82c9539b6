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
#include "shipland/sim/roles.hpp"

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
  nlohmann::json outputs = nlohmann::json::array();  // per topic written: published, last_seq
};

// How completely one per-step topic is in the recording.
struct TopicCoverage {
  std::string table, topic;
  std::int64_t stored = 0;                                    // rows
  std::int64_t distinct = 0;                                  // seqs
  std::int64_t last_seq = -1;                                 // the newest seq stored
  std::int64_t missing = 0;                                   // seqs in 0 ... last_seq not stored
  std::vector<std::pair<std::int64_t, std::int64_t>> ranges;  // the first 10 missing ranges
  std::int64_t invalid = 0;  // stored with refused_as (every consumer refused them)
  std::int64_t refused = 0;  // not stored (table refused: second writer, repeated seq)
  // From the writer's latest ComponentStatus (OutputStatus), where the recording has one.
  std::optional<std::int64_t> published, writer_last_seq;
  // Seqs the writer published that are not stored, as of that status (0 where unknown).
  std::int64_t Lost() const {
    return published ? std::max<std::int64_t>(*published - distinct, 0) : 0;
  }
  // Steps its writer passed without publishing (realtime, after a stall); 0 when unknown.
  std::int64_t Unpublished() const {
    return published ? std::max<std::int64_t>(*writer_last_seq + 1 - *published, 0) : 0;
  }
};

// The samples of one per-step topic with a NaN or infinite value, or one outside the physical
// envelope that every reader checks (refused_as out_of_envelope): how many, and the first.
struct NonFinite {
  std::string table, topic;
  std::int64_t samples = 0;     // with at least one non-finite field
  std::int64_t injected = 0;    // of those, ones whose every non-finite field a corrupt fault
                                // of the recorded schedule names (the run's own doing)
  std::int64_t first_seq = -1;  // the first sample not explained by a fault (-1: none)
  double first_t_s = 0.0;
  std::string first_fields;  // its non-finite fields, "z2_m, w2_mps"
};

// One row of `fault_event`: a fault of the schedule as the launch applied it.
struct FaultRow {
  std::int64_t publish_system_ns = 0;
  std::int64_t index = 0;
  std::string kind, target, topic, field, detail;  // kind as recorded
  // The kind as shipland knows it: nothing for a name it does not (a foreign recording).
  std::optional<config::FaultSpec::Kind> Kind() const { return config::FaultKindFromString(kind); }
  double at_s = 0.0, duration_s = 0.0, run_time_s = 0.0;
};

// One row of `touchdown`: the plant's record of a touchdown.
struct TouchdownRow {
  std::int64_t seq = 0;
  double sim_time_s = 0.0, sink_speed_mps = 0.0, miss_distance_m = 0.0;
  double deck_roll_rad = 0.0, deck_pitch_rad = 0.0, deck_heave_rate_mps = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0;
  bool within_limits = false;
  std::string outside;
};

// Publish and receive times of one recorded sample.
struct Timing {
  std::int64_t publish_system_ns = 0, publish_steady_ns = 0;
  std::int64_t receive_system_ns = 0, receive_steady_ns = 0;
};

class RecordingReader;
// The first touchdown of a recording as the plant role recorded it, or none: the Touchdown
// event whose seq is the first of the plant's valid QuadrotorState samples with the gear on the
// deck. An event the states do not bear out (a forged one, or one of another run) is not taken;
// each is described in *unmatched where given.
std::optional<sim::TouchdownSample> FirstTouchdown(const std::string& recording,
                                                   std::vector<std::string>* unmatched = nullptr);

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
  // The touchdowns recorded (none for a run without quadrotor.gear, or one made before).
  std::vector<TouchdownRow> Touchdowns() const;
  // Every row of an event table (component_status, fault_event, touchdown, refused) as a JSON
  // object of its columns, in receive order; the JSON columns of component_status (inputs,
  // outputs, figures) as JSON. None for a table the recording lacks; throws RecordingError for
  // a table that is not one of those.
  std::vector<nlohmann::json> EventRows(const std::string& table) const;
  // The first seq of a valid QuadrotorState sample with the gear on the deck, or none.
  std::optional<std::int64_t> FirstOnDeckSeq() const;

  // True when the recorder closed the file (meta closed_system_ns); a recording without it was
  // cut short (recorder or launch killed) and holds what had been committed.
  bool Closed() const;
  // Per per-step table: what is stored, what is missing and what the writer says it sent.
  std::vector<TopicCoverage> Coverage() const;
  // Per per-step table with a non-finite or out-of-envelope value in any stored sample.
  std::vector<NonFinite> NonFiniteSamples() const;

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
