// A run's figures from its recorded ComponentStatus (what `shipland bench` reports of a realtime
// run): per consumer input over the whole run, the samples received, the deadline misses and the
// publish-to-receive latency (the histograms of every status summed, as the aggregator sums its
// window); per component the CPU use over a span of publish times (the aggregator's formula);
// the plant's state->command latency from its final figures.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace shipland::monitor {

// One recorded ComponentStatus, as a recording holds it (recording::StatusRow).
struct RecordedStatus {
  std::string component;
  bool running = false;
  std::int64_t publish_system_ns = 0;
  double cpu_time_s = 0.0;
  std::int64_t offered_deadline_missed = 0;
  nlohmann::json inputs = nlohmann::json::array();  // per input: counters and histograms
  std::map<std::string, double> figures;
};

// CPU use in % of one core from a process's CPU time at two publish times (ns).
double CpuPercent(double cpu0_s, std::int64_t t0_ns, double cpu1_s, std::int64_t t1_ns);
// The same over the first and last of (publish ns, CPU s) points within [from, to]; nothing
// where fewer than two lie there.
std::optional<double> CpuPercentWithin(const std::vector<std::pair<std::int64_t, double>>& rows,
                                       std::int64_t from, std::int64_t to);
// {commands, p50_us, p99_us, max_us} of the plant's final status; throws std::runtime_error
// when no status of the plant has them.
nlohmann::json EndToEnd(const std::vector<RecordedStatus>& statuses);
// {inputs: [{topic, consumer, received, deadline_missed, latency_p50_us, latency_p99_us,
// latency_max_us}], deadline_missed_total, components: [{name, offered_deadline_missed,
// cpu_percent_without_monitor, cpu_percent_with_monitor, monitor_overhead}]}: the monitor was
// attached at attach_ns (system clock); the recorder is left out.
nlohmann::json RunFigures(const std::vector<RecordedStatus>& statuses, std::int64_t attach_ns);

}  // namespace shipland::monitor
