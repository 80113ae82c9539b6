// Recording every shipland topic to SQLite, and exporting a recording to CSV.
//
// A recording holds: table `meta` (key, value: the scenario file and its text, mode, domain,
// version, start time), table `topics` (topic, table_name, type_name, idl: the IDL text), one
// table per per-step topic (the stamp columns seq, sim_time_s, publish_system_ns,
// publish_steady_ns, receive_system_ns, receive_steady_ns, then one column per number of the
// sample), and `component_status`.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include "shipland/sim/summary.hpp"

namespace shipland::dds {
class LoopbackBus;
}

namespace shipland::recording {

class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RecorderOptions {
  int domain = 0;
  std::string out;            // the SQLite file; replaced if it exists
  std::string scenario_file;  // stored with its text, so that export can rebuild the run
  std::string mode;           // "lockstep" or "realtime"; empty: the scenario's
  std::string qos_file;       // empty: the project's
  std::string host_name;      // named in its ComponentStatus; empty: gethostname()
  // Tests: record from this in-process bus instead of a DDS domain.
  dds::LoopbackBus* loopback = nullptr;
};

// Records until stop becomes true, or every per-step topic has delivered its last step, or
// nothing arrived for timing.startup_timeout_s after the first sample. Returns samples stored
// per table. Throws RecordingError, config::ConfigError or dds::DdsError.
std::map<std::string, std::int64_t> Record(const RecorderOptions& options,
                                           const std::atomic<bool>& stop);

// Samples per table in a recording.
std::map<std::string, std::int64_t> CountSamples(const std::string& recording);

struct ExportResult {
  std::int64_t rows = 0;
  sim::Summary summary;
};

// Writes DIR/trajectory.csv (the schema of `shipland sim`) and DIR/summary.json from a
// recording, and with per_topic also DIR/<table>.csv for every table.
ExportResult Export(const std::string& recording, const std::string& dir, bool per_topic,
                    double wall_time_s = 0.0);

}  // namespace shipland::recording
