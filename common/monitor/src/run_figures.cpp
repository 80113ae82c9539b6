#include "shipland/monitor/run_figures.hpp"

#include <algorithm>
#include <stdexcept>

#include "shipland/dds/latency_histogram.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::monitor {

namespace topo = shipland::sim::topology;

double CpuPercent(double cpu0_s, std::int64_t t0_ns, double cpu1_s, std::int64_t t1_ns) {
  const double span_s = static_cast<double>(t1_ns - t0_ns) / 1e9;
  return span_s > 0 ? 100.0 * (cpu1_s - cpu0_s) / span_s : 0.0;
}

std::optional<double> CpuPercentWithin(const std::vector<std::pair<std::int64_t, double>>& rows,
                                       std::int64_t from, std::int64_t to) {
  const std::pair<std::int64_t, double>* first = nullptr;
  const std::pair<std::int64_t, double>* last = nullptr;
  for (const auto& r : rows) {
    if (r.first < from || r.first > to) continue;
    if (first == nullptr) first = &r;
    last = &r;
  }
  if (first == nullptr || first == last) return std::nullopt;
  return CpuPercent(first->second, first->first, last->second, last->first);
}

nlohmann::json EndToEnd(const std::vector<RecordedStatus>& statuses) {
  const RecordedStatus* plant_final = nullptr;
  for (const auto& s : statuses) {
    if (s.component == topo::kQuadrotorPlant && s.figures.count("state_to_command_p50_us")) {
      plant_final = &s;
    }
  }
  if (plant_final == nullptr) {
    throw std::runtime_error("the recording has no state->command latency of the plant");
  }
  const auto& fig = plant_final->figures;
  return {{"commands", static_cast<std::int64_t>(fig.at("state_to_command_commands"))},
          {"p50_us", fig.at("state_to_command_p50_us")},
          {"p99_us", fig.at("state_to_command_p99_us")},
          {"max_us", fig.at("state_to_command_max_us")}};
}

namespace {
struct InputSum {
  dds::LatencyCounts counts{};
  double max_us = 0;
  std::uint64_t deadline_missed = 0, received = 0;
};
}  // namespace

nlohmann::json RunFigures(const std::vector<RecordedStatus>& statuses, std::int64_t attach_ns) {
  std::map<std::pair<std::string, std::string>, InputSum> inputs;           // (topic, consumer)
  std::map<std::string, std::vector<std::pair<std::int64_t, double>>> cpu;  // while running
  std::map<std::string, std::int64_t> offered;
  for (const auto& s : statuses) {
    if (s.component == topo::kRecorder) continue;
    if (s.running) cpu[s.component].emplace_back(s.publish_system_ns, s.cpu_time_s);
    offered[s.component] = std::max(offered[s.component], s.offered_deadline_missed);
    for (const auto& i : s.inputs) {
      InputSum& in = inputs[{i["topic"].get<std::string>(), s.component}];
      const auto& h = i["latency_hist"];
      for (int b = 0; b < dds::kLatencyBuckets && b < static_cast<int>(h.size()); ++b) {
        in.counts[b] += h[b].get<std::uint32_t>();
      }
      in.max_us = std::max(in.max_us, i["latency_max_us"].get<double>());
      in.deadline_missed = std::max(in.deadline_missed, i["deadline_missed"].get<std::uint64_t>());
      in.received = std::max(in.received, i["received"].get<std::uint64_t>());
    }
  }
  nlohmann::json out;
  out["inputs"] = nlohmann::json::array();
  std::uint64_t misses = 0;
  for (const auto& [key, in] : inputs) {
    misses += in.deadline_missed;
    out["inputs"].push_back({{"topic", key.first},
                             {"consumer", key.second},
                             {"received", in.received},
                             {"deadline_missed", in.deadline_missed},
                             {"latency_p50_us", dds::LatencyQuantileUs(in.counts, 0.5, in.max_us)},
                             {"latency_p99_us", dds::LatencyQuantileUs(in.counts, 0.99, in.max_us)},
                             {"latency_max_us", in.max_us}});
  }
  out["deadline_missed_total"] = misses;
  out["components"] = nlohmann::json::array();
  constexpr std::int64_t kSecond = 1000000000;
  for (const auto& [comp, rows] : cpu) {
    if (rows.empty()) continue;
    // A second after the first status (the start-up is not the loop), and from two seconds
    // after the monitor joined.
    const auto before = CpuPercentWithin(rows, rows.front().first + kSecond, attach_ns);
    const auto after = CpuPercentWithin(rows, attach_ns + 2 * kSecond, rows.back().first);
    nlohmann::json c = {{"name", comp}, {"offered_deadline_missed", offered[comp]}};
    c["cpu_percent_without_monitor"] = before ? nlohmann::json(*before) : nlohmann::json(nullptr);
    c["cpu_percent_with_monitor"] = after ? nlohmann::json(*after) : nlohmann::json(nullptr);
    c["monitor_overhead"] = before && after && *before > 0 ? nlohmann::json(*after / *before - 1.0)
                                                           : nlohmann::json(nullptr);
    out["components"].push_back(c);
  }
  return out;
}

}  // namespace shipland::monitor
