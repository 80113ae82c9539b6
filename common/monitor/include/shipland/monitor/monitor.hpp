// Joins a domain and keeps every shipland component's ComponentStatus over a sliding window.
// Each component measures what it receives and uses (dds/latency_histogram.hpp); the monitor
// subscribes to ComponentStatus alone, so it costs the running system one reader at 1 Hz per
// component and cannot disturb the per-step topics.
//
// Per input of a component (a topic as that consumer sees it): the rate it received at, the
// latency from publish to receive and the age of the samples when it used them (p50 / p99 /
// max, from the summed histograms of the window), and its deadline, lost-sample and liveliness
// counters. Latency and age are on the consumer's steady clock when the writer is on its host,
// else on the system clock and marked cross-host: that figure is only as good as the hosts'
// clock synchronisation.
#pragma once

#include <array>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ShiplandTypes.h"
#include "shipland/dds/endpoints_common.hpp"
#include "shipland/dds/latency_histogram.hpp"

namespace shipland::monitor {

// A component's state as the monitor sees it: the one its newest ComponentStatus says, or
// missing when it has been silent (never heard, or longer than the missing-after time).
enum class State { kStarting, kRunning, kDegraded, kStopped, kMissing };
const char* ToString(State s);  // "starting", "running", "degraded", "stopped", "missing"
State StateOf(msg::ComponentState s);

struct ComponentView {
  std::string name;  // sim::topology::InstanceName: "landing_controller#standby" for a standby
  int instance = 0;
  // Where the component runs a standby: "active" for the instance its consumers use (most of
  // them, where they differ for a moment), "standby" for the other; empty otherwise.
  std::string role;
  std::string host;
  int pid = 0;
  State state = State::kMissing;
  double status_age_s = -1.0;  // since the last ComponentStatus; < 0: never seen
  std::uint64_t samples_published = 0;
  std::uint32_t offered_deadline_missed = 0;
  double cpu_time_s = 0.0;      // the process's CPU time since start
  double cpu_percent = 0.0;     // of one core, over the window (0 until two statuses)
  std::string scenario_digest;  // of the scenario file the component read
  std::map<std::string, double> figures;
  // Statuses under this name from another process while this one is alive (a forgery, or two
  // processes started as one component): refused, with the latest impostor.
  std::uint64_t impostor_statuses = 0;
  std::string impostor;  // "pid 123 on host x"
};

struct InputView {
  std::string topic;
  std::string consumer;  // the component reading it
  double rate_hz = 0.0;  // samples received per second over the window (0 until two statuses)
  double latency_p50_us = 0.0, latency_p99_us = 0.0, latency_max_us = 0.0;
  bool latency_cross_host = false;
  // Whether the consumer measured any latency in the window (the recorder does not).
  bool latency_measured = false;
  double age_p50_us = 0.0, age_p99_us = 0.0, age_max_us = 0.0;
  bool age_cross_host = false;
  // The consumer's deployment says its clock is synchronised with the other hosts'; when not,
  // cross-host figures are marked unusable.
  bool clocks_synchronised = true;
  std::uint64_t received = 0, used = 0;  // totals since the consumer started
  std::uint64_t deadline_missed = 0, samples_lost = 0, liveliness_changes = 0;  // totals
  // Samples the consumer's reader refused (dds/validation.hpp), per reason, and the latest.
  std::array<std::uint64_t, dds::kRefusalReasons> refused{};
  std::uint64_t refused_total = 0;
  std::string last_refusal;
  // Where the topic's writer runs a standby: the instance the consumer uses (-1: none yet), its
  // failovers since start and the first step of the latest.
  int source_instance = -1;
  std::uint64_t failovers = 0;
  std::int64_t last_failover_seq = -1;
  std::int64_t last_failover_from_seq = -1;
  // Publish -> receive histogram of the statuses that arrived since the previous Take() (for
  // the Prometheus histogram), in the buckets of dds/latency_histogram.hpp.
  std::array<std::uint64_t, dds::kLatencyBuckets> new_latency_counts{};
};

struct Snapshot {
  double window_s = 0.0;
  std::vector<ComponentView> components;
  std::vector<InputView> inputs;  // by topic, then consumer
  bool any_missing = false;
  bool any_deadline_missed = false;
  // The components (recorder included) report more than one scenario digest: the processes
  // of this run read different scenario files.
  bool scenarios_differ = false;
};

// Each component's role where it runs a standby (ComponentView::role), from which instance its
// consumers use (InputView::source_instance).
void AssignRoles(Snapshot& snap);

// What the monitor and the launch know of the components: every ComponentStatus kept over a
// sliding window, per component, and a Snapshot of them at a time. No middleware: the monitor
// feeds it from its reader, a test feeds it directly. This is the one place that decides
// whether a component is alive (missing after missing_after_s of silence, unless it said it
// stopped).
class StatusAggregator {
 public:
  StatusAggregator(std::vector<std::string> expected, double window_s, double missing_after_s);
  ~StatusAggregator();
  // A status received at receive_steady_ns (this host's steady clock).
  void Add(const msg::ComponentStatus& status, std::int64_t receive_steady_ns);
  // The components and their inputs as of now_steady_ns. InputView::new_latency_counts holds
  // what arrived since the last Take that consumed it (consume_new); a Take for liveness
  // alone passes false and leaves them for the next metrics update.
  Snapshot Take(std::int64_t now_steady_ns, bool consume_new = true);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The aggregator fed by a ComponentStatus reader on a domain.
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

// The clock a figure was taken on: "steady" (same host), "system" (cross-host, clocks
// synchronised) or "system-unsynchronised" (cross-host, clocks not synchronised: unusable).
std::string ClockName(bool cross_host, bool clocks_synchronised);

// The snapshot's figures in the Prometheus text format on http://BIND:PORT/metrics
// (prometheus-cpp): gauges per component and input, counters' totals, and a histogram of the
// publish-to-receive latency of every sample each input received.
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
