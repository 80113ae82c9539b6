// Recording every shipland topic to SQLite, and exporting a recording to CSV.
//
// A recording holds: table `meta` (key, value: the scenario file and its text, mode, domain,
// version, start time), table `topics` (topic, table_name, type_name, idl: the IDL text), one
// table per per-step topic (the stamp columns seq, sim_time_s, publish_system_ns,
// publish_steady_ns, receive_system_ns, receive_steady_ns, then one column per number of the
// sample, then refused_as: NULL, or the reason every consumer refuses that sample for, such as
// "not_finite: z2_m = nan"), `component_status` (with each writer's OutputStatus as outputs),
// `refused` (samples not stored: a second writer, a repeated or backward seq) and
// `fault_event`. meta closed_system_ns and recorder_counts are written when the recorder
// closes the file; without them the recording was cut short.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "shipland/recording/reader.hpp"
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
  std::string out;  // the SQLite (or MCAP) file; replaced if it exists
  // "sqlite" (the recording every shipland tool reads) or "mcap": the run as one MCAP file
  // (export --mcap's channels), written chunk by chunk, each whole chunk at most
  // kMcapChunkSeconds old: a SIGKILLed recorder leaves every chunk before that readable.
  std::string format = "sqlite";
  std::string scenario_file;  // stored with its text, so that export can rebuild the run
  std::string mode;           // "lockstep" or "realtime"; empty: the scenario's
  std::string qos_file;       // empty: the project's
  std::string host_name;      // named in its ComponentStatus; empty: gethostname()
  std::string standby;        // --standby: replaces the scenario's standby.components
  // Tests: record from this in-process bus instead of a DDS domain.
  dds::LoopbackBus* loopback = nullptr;
  double teardown_bound_s = 5.0;  // dds::kTeardownBoundS
};

inline constexpr double kMcapChunkSeconds = 1.0;

struct RecordResult {
  std::map<std::string, std::int64_t> counts;   // rows stored per table
  std::map<std::string, std::int64_t> missing;  // seqs before the newest stored that are not
  bool reached_end = false;                     // every per-step table has the horizon's last step
  bool teardown_finished = true;                // false: DDS did not end within its bound (ExitNow)
};

// Records until stop becomes true, or every per-step topic has delivered its last step, or
// nothing arrived for timing.startup_timeout_s after the first sample; then closes the file
// (meta closed_system_ns) and tears DDS down within dds::kTeardownBoundS. Throws
// RecordingError, config::ConfigError or dds::DdsError.
RecordResult Record(const RecorderOptions& options, const std::atomic<bool>& stop);

// Samples per table in a recording.
std::map<std::string, std::int64_t> CountSamples(const std::string& recording);

struct ExportResult {
  std::int64_t rows = 0;
  sim::Summary summary;      // finite: also false for a non-finite sample in any table
  bool closed = true;        // the recorder closed the file (else it was cut short)
  bool complete = true;      // closed, and every per-step table reaches the horizon's last step
  std::int64_t missing = 0;  // seqs missing inside the recorded range, over every table
  std::int64_t lost = 0;     // of those, published by their writer (lost on the way)
  // Quadrotor steps not in trajectory.csv because the VesselState, or the DisturbanceEstimate,
  // that the controller's LandingStatus names is not in the recording.
  std::int64_t left_out_vessel = 0, left_out_estimate = 0;
  // Where the run first went non-finite: "shipland/quadrotor_state seq 5123 (t = 5.123 s):
  // p_E_m_0, ..." (empty when finite).
  std::string first_non_finite;
  std::vector<TopicCoverage> coverage;
};

// For people: what the recording holds and where it is short, one line each; warning is set
// when any line is one (missing or lost samples, a recording cut short, a non-finite run).
std::vector<std::string> ExportReport(const ExportResult& r, bool* warning);

// Writes DIR/trajectory.csv (the schema of `shipland sim`) and DIR/summary.json from a
// recording, and with per_topic also DIR/<table>.csv for every table. Realtime rows pair each
// QuadrotorState with the VesselState and DisturbanceEstimate its command was computed from
// (LandingStatus.vessel_seq, estimate_seq), and take e1, e2 from the controller where it was
// tracking. summary.json says what the recording holds ("recording": closed, complete, per
// topic stored / missing / lost) and where the run first went non-finite.
ExportResult Export(const std::string& recording, const std::string& dir, bool per_topic,
                    double wall_time_s = 0.0);

struct McapExportOptions {
  std::string compression = "zstd";   // zstd, lz4 or none
  std::size_t chunk_bytes = 1 << 20;  // uncompressed records per chunk
};
struct McapExportResult {
  std::map<std::string, std::uint64_t> messages;  // per channel topic
  std::uint64_t chunks = 0, bytes = 0;
};
// Writes the recording as an MCAP file (mcap/mcap.hpp): every per-step table as a cdr
// channel in the bytes its DDS readers received (a state with the simulation truth it
// carried), log time the receive time and publish time the publish time (system clock), and
// the events as json channels; messages in log-time order. Throws RecordingError (not a
// recording) or mcap::McapError (the file cannot be written, an unknown compression).
McapExportResult ExportMcap(const std::string& recording, const std::string& out,
                            const McapExportOptions& options);

}  // namespace shipland::recording
