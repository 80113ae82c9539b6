// The supervisor's state and its pieces, shared by its files (supervisor*.cpp).
#pragma once

#include "shipland/launch/supervisor.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <thread>
#include "ShiplandTypesPubSubTypes.h"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/topics.hpp"
#include "shipland/dds/transport.hpp"
#include "shipland/dds/validation.hpp"
#include "shipland/launch/fault_clock.hpp"
#include "shipland/launch/liveness.hpp"
#include "shipland/launch/process.hpp"
#include "shipland/launch/progress.hpp"
#include "shipland/monitor/monitor.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::launch {

using Clock = std::chrono::steady_clock;

// The monitor's view of a component, or nullptr.
const monitor::ComponentView* Find(const monitor::Snapshot& s, const std::string& name);
bool Succeeded(int status);

struct Supervisor::Impl {
  const Plan& plan;
  const Request& request;
  int domain;
  std::string bin;
  ProcessSet procs;
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::Reader<msg::LandingStatusPubSubType>> landing;
  std::unique_ptr<dds::Reader<msg::ComponentStatusPubSubType>> status;
  std::unique_ptr<monitor::StatusAggregator> statuses;
  std::unique_ptr<monitor::MetricsExporter> metrics;
  Clock::time_point start = Clock::now();
  std::set<std::string> mismatched;
  LivenessJudge::Settings judge_settings;
  // The fault schedule as applied here.
  std::unique_ptr<dds::Writer<msg::FaultEventPubSubType>> fault_writer;
  std::optional<Clock::time_point> run_t0;  // run time 0, from the controller's LandingStatus
  std::unique_ptr<FaultClock> fault_clock;
  std::unique_ptr<LivenessJudge> judge;
  std::set<std::string> killed_by_schedule, frozen;  // processes
  std::map<std::size_t, std::string> frozen_as;      // a freeze of the schedule: its process
  std::map<std::string, Clock::time_point> thawed_at;
  std::vector<std::string> deaths;  // unscheduled, realtime: reported at the end
  // standby.restart: each process as started, to start it again; the restarts so far.
  std::map<std::string, ProcessSpec> specs;
  std::map<std::string, int> restarts_of;          // by process name
  std::map<std::string, std::set<int>> dead_pids;  // a restarted process: its dead ones
  static constexpr int kMaxRestarts = 5;           // of one process: then it is a death as without
  bool Restart(const Child& dead, const std::string& what);
  bool recorder_lost = false;

  bool realtime() const { return plan.mode == sim::TimingMode::kRealtime; }

  double RunTime(Clock::time_point now) const {
    return run_t0 ? std::chrono::duration<double>(now - *run_t0).count() : -1.0;
  }

  Child* LocalChild(const std::string& name) {
    for (auto& c : procs.children()) {
      if (c.name == name && !c.exited) return &c;
    }
    return nullptr;
  }

  // Whether the silence of a component is the schedule's doing (frozen, or just thawed).
  bool SilenceScheduled(const std::string& name, Clock::time_point now) const {
    if (frozen.count(name)) return true;
    const auto it = thawed_at.find(name);
    return it != thawed_at.end() &&
           now - it->second < std::chrono::duration<double>(request.status_timeout_s + 2.0);
  }

  // Until then, a component's silence is not judged: the launch itself was not running.
  Clock::time_point silence_grace_until{};

  Impl(const Plan& p, const Request& r, int d, std::string b)
      : plan(p), request(r), domain(d), bin(std::move(b)) {}

  void Join();
  void Prepare();
  int Watch(const std::atomic<bool>& interrupted, bool show_progress);

  // For liveness: leaves the new histograms to the metrics update.
  monitor::Snapshot Now() { return statuses->Take(dds::SteadyNowNs(), false); }

  double SinceStart(Clock::time_point now) const {
    return std::chrono::duration<double>(now - start).count();
  }
  bool Judging(Clock::time_point now) const { return now >= silence_grace_until; }
  int PidOf(const std::string& name) {
    for (const auto& c : procs.children()) {
      if (c.name == name && !c.exited) return c.pid;
    }
    return 0;
  }

  // The process a fault's target names now: a component with a standby names its active
  // instance (the one its consumers use), "<name>#standby" the other (docs/standby.md).
  std::string ProcessOfTarget(const std::string& target);
  // The run's time for the schedule: realtime since the run's time 0, lockstep the simulated
  // time of the newest step; < 0 before the first LandingStatus.
  double ScheduleTime(Clock::time_point now);
  void Announce(std::size_t i, const config::FaultSpec& f, double t, const std::string& detail);
  // Applies what is due of the schedule (the fault clock): this host's freezes and kills, the
  // second writers it starts, and the announcement of the topic faults its components apply.
  void ApplyFaults(Clock::time_point now);
  void Begin(std::size_t i, const config::FaultSpec& f, double t);
  void End(std::size_t i, const config::FaultSpec& f, double t, Clock::time_point now);
  // Every frozen process goes on again before anything is stopped.
  void ThawAll();
  // Starts the processes in order; false (logged) when the discovery server or the recorder
  // does not come up.
  bool StartAll();
  // Problems of the processes that exited since the last call; counts components done. In
  // realtime a death is reported and the flight goes on (one death is one death): it is a
  // problem at the end (deaths), not at once. A death the schedule caused is neither.
  int CheckExits(std::size_t* components_done);
  // A live local component whose ComponentStatus went quiet has stopped working; one that
  // never published after the startup timeout never started.
  int CheckLocal(const monitor::Snapshot& s, Clock::time_point now);
  int ActOnLocal(const Finding& f);
  // The components of the other hosts, through their ComponentStatus: discovered within the
  // peer timeout, and publishing until they stop.
  int CheckRemote(const monitor::Snapshot& s, Clock::time_point now);
  int ActOnRemote(const Finding& f);
  // Every process of the run must have read the scenario this launch read.
  int CheckScenarios(const monitor::Snapshot& s);
  // The components are done; the recorder ends by itself once it has the last step. False
  // (logged) when it failed.
  bool AwaitRecorder();
  // The discovery server outlives this host's part until the other hosts' components stop
  // (they may still be discovering each other through it).
  void KeepServerForOthers(const std::atomic<bool>& interrupted);
};

}  // namespace shipland::launch
