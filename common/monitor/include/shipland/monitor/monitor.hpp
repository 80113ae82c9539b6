// Joins a domain and keeps, for every shipland component, its last ComponentStatus, and for
// every per-step topic, its samples' arrival rate and latency over a sliding window.
//
// Latency is receive time minus the sample's publish stamp, both on one clock: the steady
// clock when the writer is on this host (Fast DDS's GUID host id), else the system clock, and
// the topic is then marked cross-host: that figure is only as good as the hosts' clock
// synchronisation.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace shipland::monitor {

struct ComponentView {
  std::string name;
  std::string host;
  int pid = 0;
  std::string state;           // starting, running, degraded, stopped; "missing" when silent
  double status_age_s = -1.0;  // since the last ComponentStatus; < 0: never seen
  std::uint64_t samples_published = 0;
  std::uint32_t offered_deadline_missed = 0;
};

struct TopicView {
  std::string topic;
  double rate_hz = 0.0;
  double latency_p50_us = 0.0, latency_p99_us = 0.0, latency_max_us = 0.0;
  bool cross_host = false;  // some writer is on another host: system-clock latency
  std::uint64_t received = 0;
  // As the components that read the topic counted them (totals since each started).
  std::uint64_t deadline_missed = 0;
  std::uint64_t samples_lost = 0;
  std::uint64_t liveliness_changes = 0;
  std::vector<double> new_latencies_us;  // every sample's latency since the previous Take()
};

struct Snapshot {
  double window_s = 0.0;
  std::vector<ComponentView> components;
  std::vector<TopicView> topics;
  bool any_missing = false;
  bool any_deadline_missed = false;
};

class Monitor {
 public:
  // expected: components listed as missing until they report. A component silent for more
  // than missing_after_s counts as missing.
  Monitor(int domain, const std::string& qos_file, std::vector<std::string> expected,
          double window_s = 5.0, double missing_after_s = 2.0);
  ~Monitor();

  Snapshot Take();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::string FormatTable(const Snapshot& s, int domain);

// The snapshot's figures in the Prometheus text format on http://BIND:PORT/metrics
// (prometheus-cpp): gauges per component and topic, counters' totals, and a histogram of the
// publish-to-receive latency of every sample.
class MetricsExporter {
 public:
  MetricsExporter(const std::string& bind_address, int port);  // throws std::runtime_error
  ~MetricsExporter();
  void Update(const Snapshot& s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
nlohmann::json ToJson(const Snapshot& s);

}  // namespace shipland::monitor
