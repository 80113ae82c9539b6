// The supervisor's run: its participant, its preparation, the watch loop and the verdict. Its
// pieces are in supervisor_start.cpp, supervisor_faults.cpp and supervisor_checks.cpp; the pure
// fault clock and liveness judge in fault_clock.cpp and liveness.cpp.
#include "supervisor_impl.hpp"

#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <thread>

namespace shipland::launch {

namespace topics = shipland::dds::topics;

bool Succeeded(int status) {
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

const monitor::ComponentView* Find(const monitor::Snapshot& s, const std::string& name) {
  for (const auto& c : s.components) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

Supervisor::Supervisor(const Plan& plan, const Request& request, int domain, std::string bin)
    : impl_(std::make_unique<Impl>(plan, request, domain, std::move(bin))) {}

Supervisor::~Supervisor() {
  impl_->procs.StopAll(std::chrono::milliseconds(3000));
  impl_->status.reset();
  impl_->landing.reset();
}

// The launch's own participant: the controller's LandingStatus (run time, progress), every
// ComponentStatus into the aggregation, the metrics, the fault events.
void Supervisor::Impl::Join() {
  std::vector<std::string> expected = sim::topology::RoleNames();
  for (const auto& c : plan.scenario.standby.components) {
    expected.push_back(sim::topology::InstanceName(c, 1));
  }
  statuses = std::make_unique<monitor::StatusAggregator>(expected, 5.0, request.status_timeout_s);
  participant = std::make_unique<dds::Participant>(domain, dds::DefaultQosFile(),
                                                   topics::kParticipantProfile);
  const sim::Scenario& sc = plan.scenario.scenario;
  // The launch wants the newest status only (progress, the run's time 0): best effort in both
  // modes (the realtime reader profile). A reliable reader of every lockstep status made the
  // controller keep and repair a backlog for a launch that had stalled, whose socket then lost
  // the ComponentStatus it needed (tests/integration/launch_stalled.sh under load).
  landing = std::make_unique<dds::Reader<msg::LandingStatusPubSubType>>(
      *participant, topics::kLandingStatus,
      topics::StepProfile(topics::StepEndpoint::kReader, sim::TimingMode::kRealtime), nullptr,
      nullptr,
      dds::MakeStepGate<msg::LandingStatus>(topics::kLandingStatus, sc, plan.scenario.standby,
                                            dds::StepRule::kAny),
      plan.mode == sim::TimingMode::kLockstep
          ? 0.0
          : sim::topology::DeadlineS(sc, topics::kLandingStatus));
  monitor::StatusAggregator* agg = statuses.get();
  status = std::make_unique<dds::Reader<msg::ComponentStatusPubSubType>>(
      *participant, topics::kComponentStatus, topics::kStatusReaderProfile,
      [agg](const dds::Received<msg::ComponentStatus>& r) {
        agg->Add(r.sample, r.receive_steady_ns);
      });
  // Metrics for dashboards, when the scenario asks for them (monitoring.metrics_port).
  const auto& mon = plan.scenario.monitoring;
  if (mon.metrics_port > 0) {
    metrics = std::make_unique<monitor::MetricsExporter>(mon.metrics_bind, mon.metrics_port);
    spdlog::info("metrics on http://{}:{}/metrics", mon.metrics_bind, mon.metrics_port);
  }
  if (!plan.faults.empty()) {
    fault_writer = std::make_unique<dds::Writer<msg::FaultEventPubSubType>>(
        *participant, topics::kFaultEvent, topics::kFaultWriterProfile);
  }
}

// The fault clock, the liveness judge and the processes' priority.
void Supervisor::Impl::Prepare() {
  fault_clock = std::make_unique<FaultClock>(plan.faults, [this](const config::FaultSpec& f) {
    using K = config::FaultSpec::Kind;
    return (f.kind != K::kFreeze && f.kind != K::kKill) || plan.IsLocal(f.target);
  });
  for (const auto& f : plan.faults) spdlog::info("fault scheduled: {} ({})", f.Describe(), f.where);
  judge_settings.startup_s = plan.scenario.timing.startup_timeout_s + request.status_timeout_s;
  judge_settings.status_timeout_s = request.status_timeout_s;
  judge_settings.peer_timeout_s = plan.peer_timeout_s;
  judge_settings.host_names = {plan.me().name, dds::HostName()};
  judge = std::make_unique<LivenessJudge>(judge_settings);
  if (const std::string why = CheckNiceIncrement(request.nice_increment); !why.empty()) {
    spdlog::warn(
        "the processes run at the launcher's priority: changing the niceness by {} needs root "
        "or CAP_SYS_NICE ({}); other work on this machine can starve them (--nice 0 says this "
        "is intended)",
        request.nice_increment, why);
  } else {
    procs.SetNiceIncrement(request.nice_increment);
  }
}

// Until the local components are done: faults, exits, liveness, scenarios, metrics, progress.
// The problems found (0: the components are done), or -1 when interrupted.
int Supervisor::Impl::Watch(const std::atomic<bool>& interrupted, bool show_progress) {
  std::size_t local_components = 0;  // the components' processes (their standbys too)
  for (const auto& c : procs.children()) {
    if (c.name != sim::topology::kRecorder && c.name != "discovery_server") ++local_components;
  }
  std::size_t components_done = 0;
  int failures = 0;
  auto next_metrics = Clock::now();
  auto last_turn = Clock::now();
  Progress progress("launch", plan.steps, show_progress);
  while (components_done < local_components && failures == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!fault_clock->empty()) ApplyFaults(Clock::now());
    if (interrupted.load()) return -1;
    failures += CheckExits(&components_done);
    if (failures > 0) break;
    const auto now = Clock::now();
    if (now - last_turn > std::chrono::milliseconds(500)) {
      // The launch itself did not run for a while (stopped, starved of CPU): the statuses it has
      // not read yet are not the components' silence. It judges silence again once it has had
      // as long again, and a second, to catch up (tests/integration/launch_stalled.sh).
      silence_grace_until = now + (now - last_turn) + std::chrono::seconds(1);
    }
    last_turn = now;
    const monitor::Snapshot s = Now();
    failures += CheckLocal(s, now) + CheckRemote(s, now) + CheckScenarios(s);
    if (metrics && now >= next_metrics) {
      next_metrics += std::chrono::seconds(1);
      metrics->Update(statuses->Take(dds::SteadyNowNs(), true));
    }
    if (const auto l = landing->mailbox().Latest()) {
      progress.Update(static_cast<std::int64_t>(l->sample.stamp().seq()));
    }
  }
  if (failures == 0) progress.Finish();
  return failures;
}

int Supervisor::Run(const std::atomic<bool>& interrupted, bool show_progress) {
  Impl& m = *impl_;
  m.Join();
  m.Prepare();
  m.start = Clock::now();
  if (!m.StartAll()) {
    m.procs.StopAll(std::chrono::milliseconds(3000));
    return 1;
  }
  const int failures = m.Watch(interrupted, show_progress);
  m.ThawAll();
  if (failures < 0) {
    spdlog::warn("interrupted: stopping every component");
    m.procs.StopAll(std::chrono::milliseconds(3000));
    return 130;
  }
  if (failures > 0) {
    m.procs.StopAll(std::chrono::milliseconds(3000));
    spdlog::error("launch failed: {} problem(s); every process is stopped", failures);
    return 1;
  }
  if (m.fault_writer) m.fault_writer->WaitForAcknowledgments(2.0);
  if (!m.recorder_lost && !m.AwaitRecorder()) return 1;
  m.KeepServerForOthers(interrupted);
  if (!m.deaths.empty() || m.recorder_lost) {
    for (const auto& d : m.deaths) spdlog::error("during the flight: {}", d);
    if (m.recorder_lost) spdlog::error("during the flight: the recorder died");
    spdlog::error("launch failed: {} component problem(s) during the flight",
                  m.deaths.size() + (m.recorder_lost ? 1 : 0));
    return 1;
  }
  return 0;
}

}  // namespace shipland::launch
