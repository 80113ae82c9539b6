// `shipland record` and `shipland export`.
#include <spdlog/spdlog.h>

#include <csignal>

#include "commands.hpp"
#include "shipland/config/scenario_config.hpp"
#include "shipland/dds/fastdds_log.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/teardown.hpp"
#include "shipland/recording/recording.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::tools {

namespace {

std::atomic<bool> g_stop_recording{false};
void OnStop(int) {
  g_stop_recording.store(true);
}

int RunRecord(const recording::RecorderOptions& o) {
  std::signal(SIGINT, OnStop);
  std::signal(SIGTERM, OnStop);
  dds::FastDdsLogGuard log_guard;
  try {
    const auto r = recording::Record(o, g_stop_recording);
    std::string line;
    std::int64_t missing = 0;
    for (const auto& [table, n] : r.counts) {
      const std::int64_t m = r.missing.at(table);
      missing += m;
      line +=
          m > 0 ? fmt::format(" {}={} ({} missing)", table, n, m) : fmt::format(" {}={}", table, n);
    }
    spdlog::log(missing > 0 ? spdlog::level::warn : spdlog::level::info, "recorded into {}:{}{}",
                o.out, line,
                r.reached_end ? "" : " (the horizon's last step is not in every table)");
    // The file is closed; a middleware that hangs in its teardown does not keep this process.
    if (!r.teardown_finished) dds::ExitNow(0);
    return 0;
  } catch (const config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

struct ExportOptions {
  std::string recording;
  std::string csv_dir;
  std::string mcap_file;
  recording::McapExportOptions mcap;
};

int RunMcapExport(const ExportOptions& o) {
  const auto r = recording::ExportMcap(o.recording, o.mcap_file, o.mcap);
  std::uint64_t total = 0;
  std::string line;
  for (const auto& [topic, n] : r.messages) {
    total += n;
    if (n > 0) line += fmt::format(" {}={}", topic, n);
  }
  spdlog::info("wrote {} messages in {} {} chunk(s), {} bytes, into {}:{}", total, r.chunks,
               o.mcap.compression, r.bytes, o.mcap_file, line);
  return 0;
}

int RunExport(const ExportOptions& o) {
  try {
    if (!o.mcap_file.empty()) {
      RunMcapExport(o);
      if (o.csv_dir.empty()) return 0;
    }
    const auto r = recording::Export(o.recording, o.csv_dir, true);
    spdlog::info("wrote {} trajectory rows and one CSV per topic into {}", r.rows, o.csv_dir);
    bool warning = false;
    for (const auto& line : recording::ExportReport(r, &warning)) {
      spdlog::log(warning ? spdlog::level::warn : spdlog::level::info, "{}", line);
    }
    // As `shipland launch` does: a run that went non-finite is a failed run.
    if (!r.summary.finite) {
      spdlog::error("the run is not finite (summary.json: first_non_finite): exit 1");
      return 1;
    }
    return 0;
  } catch (const recording::RecordingError& e) {
    spdlog::error("{}", e.what());  // not a recording, or not one of this shipland
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

}  // namespace

Action AddRecordCommand(CLI::App& app) {
  auto o = std::make_shared<recording::RecorderOptions>();
  o->out = "recording.sqlite";
  CLI::App* sub = app.add_subcommand(
      "record",
      "Store every sample of every shipland topic on a domain in a SQLite (or MCAP) file");
  sub->add_option("--config", o->scenario_file, "scenario file of the run (stored with it)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--domain", o->domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
  sub->add_option("--out", o->out,
                  "file to write (replaced); default recording.sqlite, with --format mcap "
                  "recording.mcap");
  sub->add_option("--format", o->format,
                  "sqlite: the recording every shipland tool reads; mcap: one MCAP file for "
                  "Foxglove and PlotJuggler (export --mcap's channels), chunks at most 1 s old")
      ->check(CLI::IsMember({"sqlite", "mcap"}))
      ->capture_default_str();
  sub->add_option("--mode", o->mode, "override the scenario's timing.mode")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  sub->add_option("--qos", o->qos_file, "Fast DDS XML QoS profile file");
  sub->add_option("--host-name", o->host_name,
                  "the host named in the recorder's ComponentStatus (default: this machine's)");
  sub->add_option("--standby", o->standby,
                  "the components of the run that have a standby (replaces the scenario's "
                  "standby.components): the recorder stores the instance its consumers use");
  auto sec = std::make_shared<std::pair<std::string, std::string>>();
  AddSecurityOptions(*sub, &sec->first, &sec->second,
                     "it joins as the recorder (reads every topic, writes only its status)");
  return [o, sec, sub] {
    if (sub->count("--out") == 0 && o->format == "mcap") o->out = "recording.mcap";
    if (!EnableSecurity(sec->first, sec->second, sim::topology::kRecorder)) return 2;
    return RunRecord(*o);
  };
}

Action AddExportCommand(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "Write a recording as CSV (trajectory.csv, summary.json, one file per table) or MCAP");
  sub->add_option("recording", o->recording, "a recording.sqlite")
      ->required()
      ->check(CLI::ExistingFile);
  auto* csv = sub->add_option("--csv", o->csv_dir,
                              "directory for trajectory.csv, summary.json and one CSV per table");
  auto* mcap = sub->add_option("--mcap", o->mcap_file,
                               "MCAP file to write (replaced): every topic with its IDL schema, "
                               "for Foxglove, Lichtblick, PlotJuggler");
  sub->add_option("--compression", o->mcap.compression, "MCAP chunk compression")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}))
      ->capture_default_str();
  sub->add_option("--chunk-bytes", o->mcap.chunk_bytes, "MCAP uncompressed bytes per chunk")
      ->check(CLI::Range(std::size_t{4096}, std::size_t{1} << 30))
      ->capture_default_str();
  auto* group = sub->add_option_group("output", "what to write");
  group->add_option(csv);
  group->add_option(mcap);
  group->require_option(1, 2);
  return [o] { return RunExport(*o); };
}

}  // namespace shipland::tools
