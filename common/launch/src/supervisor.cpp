#include "shipland/launch/supervisor.hpp"

#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <signal.h>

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
#include "shipland/launch/process.hpp"
#include "shipland/launch/progress.hpp"
#include "shipland/monitor/monitor.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::launch {

namespace {

namespace topics = shipland::dds::topics;
using Clock = std::chrono::steady_clock;

bool Succeeded(int status) {
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

const monitor::ComponentView* Find(const monitor::Snapshot& s, const std::string& name) {
  for (const auto& c : s.components) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

}  // namespace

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
  std::set<std::string> discovered, silent, mismatched;
  // The fault schedule as applied here.
  std::unique_ptr<dds::Writer<msg::FaultEventPubSubType>> fault_writer;
  std::optional<Clock::time_point> run_t0;  // run time 0, from the controller's LandingStatus
  std::vector<bool> applied, ended;
  std::set<std::string> killed_by_schedule, frozen;
  std::map<std::string, Clock::time_point> thawed_at;
  std::vector<std::string> deaths;  // unscheduled, realtime: reported at the end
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

  void Announce(std::size_t i, const config::FaultSpec& f, double t, const std::string& detail) {
    spdlog::warn("fault {} at run time {:.3f} s: {}: {}", i, t, f.Describe(), detail);
    if (!fault_writer) return;
    msg::FaultEvent e;
    e.publish_system_ns(dds::SystemNowNs());
    e.index(static_cast<std::uint32_t>(i));
    e.kind(config::ToString(f.kind));
    e.target(f.target);
    e.topic(f.topic);
    e.field(f.field);
    e.at_s(f.at_s);
    e.duration_s(f.duration_s);
    e.run_time_s(t);
    e.detail(detail.substr(0, 160));
    fault_writer->Publish(e);
  }

  // Applies what is due of the schedule: this host's freezes and kills, the second writers it
  // starts, and the announcement of the topic faults its components apply.
  void ApplyFaults(Clock::time_point now) {
    if (const auto l = landing->mailbox().Latest(); l && !run_t0) {
      run_t0 = now - std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(l->sample.stamp().sim_time_s()));
    }
    const double t = RunTime(now);
    if (t < 0) return;
    for (std::size_t i = 0; i < plan.faults.size(); ++i) {
      const config::FaultSpec& f = plan.faults[i];
      using K = config::FaultSpec::Kind;
      const bool process = f.kind == K::kFreeze || f.kind == K::kKill;
      if (process && !plan.IsLocal(f.target)) continue;  // its host's launch applies it
      if (!applied[i] && t >= f.at_s) {
        applied[i] = true;
        if (process) {
          Child* c = LocalChild(f.target);
          if (c == nullptr) {
            Announce(i, f, t, "not applied: " + f.target + " is not running");
            continue;
          }
          if (f.kind == K::kKill) {
            killed_by_schedule.insert(f.target);
            ::kill(c->pid, SIGKILL);
            Announce(i, f, t, fmt::format("SIGKILL pid {}", c->pid));
          } else {
            frozen.insert(f.target);
            ::kill(c->pid, SIGSTOP);
            Announce(i, f, t, fmt::format("SIGSTOP pid {}", c->pid));
          }
        } else if (f.kind == K::kSecondWriter) {
          const std::string name = fmt::format("second_writer_{}", i);
          std::vector<std::string> argv = {bin + "/shipland", "inject",
                                           "--config",        request.scenario,
                                           "--domain",        std::to_string(domain),
                                           "--topic",         f.topic,
                                           "--duration",      fmt::format("{}", f.duration_s),
                                           "--mode",          sim::ToString(plan.mode)};
          Child& c = procs.Start(name, argv, plan.logs + "/" + name + ".log");
          Announce(i, f, t, fmt::format("second writer of {} started, pid {}", f.topic, c.pid));
        } else {
          Announce(i, f, t,
                   "applied by " + std::string(sim::topology::Topic(f.topic).writer) +
                       " on the samples of its time");
        }
      }
      if (applied[i] && !ended[i] && f.kind != K::kKill && t >= f.at_s + f.duration_s) {
        ended[i] = true;
        if (f.kind == K::kFreeze) {
          Child* c = LocalChild(f.target);
          if (c != nullptr) {
            ::kill(c->pid, SIGCONT);
            Announce(i, f, t, fmt::format("SIGCONT pid {}", c->pid));
          }
          frozen.erase(f.target);
          thawed_at[f.target] = now;
        } else {
          Announce(i, f, t, "ends");
        }
      }
    }
  }

  // Whether the silence of a component is the schedule's doing (frozen, or just thawed).
  bool SilenceScheduled(const std::string& name, Clock::time_point now) const {
    if (frozen.count(name)) return true;
    const auto it = thawed_at.find(name);
    return it != thawed_at.end() &&
           now - it->second < std::chrono::duration<double>(request.status_timeout_s + 2.0);
  }

  // Every frozen process goes on again before anything is stopped.
  void ThawAll() {
    for (const auto& name : frozen) {
      if (Child* c = LocalChild(name)) ::kill(c->pid, SIGCONT);
    }
    frozen.clear();
  }

  // Until then, a component's silence is not judged: the launch itself was not running.
  Clock::time_point silence_grace_until{};

  Impl(const Plan& p, const Request& r, int d, std::string b)
      : plan(p), request(r), domain(d), bin(std::move(b)) {}

  // For liveness: leaves the new histograms to the metrics update.
  monitor::Snapshot Now() { return statuses->Take(dds::SteadyNowNs(), false); }

  // Starts the processes in order; false (logged) when the discovery server or the recorder
  // does not come up.
  bool StartAll() {
    for (const ProcessSpec& spec : Processes(plan, request, domain, bin)) {
      Child& c = procs.Start(spec.name, spec.argv, spec.log_path);
      if (spec.name == "discovery_server") {
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        if (ProcessSet::HasEnded(c)) {
          procs.Poll();
          spdlog::error("the discovery server did not start: {}{} (see {})", DescribeExit(c.status),
                        LastErrorOf(c), c.log_path);
          return false;
        }
        spdlog::info("discovery server on {}:{} (pid {})", plan.server_address,
                     plan.me().discovery.server_port, c.pid);
      } else if (spec.name == sim::topology::kRecorder) {
        // Recording once it reports itself (its readers exist by then).
        const auto by = Clock::now() + std::chrono::seconds(10);
        auto heard = [&] {
          const auto* v = Find(Now(), sim::topology::kRecorder);
          return v != nullptr && v->status_age_s >= 0;
        };
        // Waiting peeks at the children: their exits are for CheckExits to report.
        while (!heard() && !ProcessSet::HasEnded(c) && Clock::now() < by) {
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        if (ProcessSet::HasEnded(c) || !heard()) {
          procs.Poll();
          spdlog::error("the recorder did not start{} (see {})", LastErrorOf(c), c.log_path);
          return false;
        }
      }
    }
    return true;
  }

  // Problems of the processes that exited since the last call; counts components done. In
  // realtime a death is reported and the flight goes on (one death is one death): it is a
  // problem at the end (deaths), not at once. A death the schedule caused is neither.
  int CheckExits(std::size_t* components_done) {
    int problems = 0;
    for (Child* c : procs.Poll()) {
      const bool ok = Succeeded(c->status);
      const std::string what = fmt::format("{} {}{} (see {})", c->name, DescribeExit(c->status),
                                           LastErrorOf(*c), c->log_path);
      if (c->name.rfind("second_writer_", 0) == 0) {
        if (!ok) spdlog::warn("{}", what);
      } else if (c->name == sim::topology::kRecorder) {
        if (!ok) {
          if (realtime() && !request.stop_on_recorder_loss) {
            spdlog::error(
                "{}: THE RUN IS NOT BEING RECORDED; the flight goes on "
                "(--stop-on-recorder-loss ends it instead)",
                what);
            recorder_lost = true;
          } else {
            spdlog::error("{}", what);
            ++problems;
          }
        }
      } else if (c->name == "discovery_server") {
        spdlog::error("the discovery server {} (see {})", DescribeExit(c->status), c->log_path);
        ++problems;
      } else if (ok) {
        ++*components_done;
      } else if (killed_by_schedule.count(c->name)) {
        spdlog::warn("{}, as the fault schedule asked; the flight goes on", what);
        ++*components_done;
      } else if (realtime()) {
        spdlog::error("{}; the flight goes on without it", what);
        deaths.push_back(what);
        ++*components_done;
      } else {
        spdlog::error("{}", what);
        ++problems;
      }
    }
    return problems;
  }

  // A live local component whose ComponentStatus went quiet has stopped working; one that
  // never published after the startup timeout never started.
  int CheckLocal(const monitor::Snapshot& s, Clock::time_point now) {
    int problems = 0;
    const auto startup = std::chrono::duration<double>(plan.scenario.timing.startup_timeout_s +
                                                       request.status_timeout_s);
    for (auto& c : procs.children()) {
      if (c.exited || c.name == sim::topology::kRecorder || c.name == "discovery_server" ||
          c.name.rfind("second_writer_", 0) == 0) {
        continue;
      }
      const auto* v = Find(s, c.name);
      // A status under this name from another process than the child is not the child's.
      const bool here = v != nullptr && (v->host == plan.me().name || v->host == dds::HostName());
      if (here && v->pid != c.pid && v->status_age_s >= 0) {
        if (silent.insert(c.name + "@pid").second) {
          spdlog::error("{} (pid {}) is not the process reporting as {} (pid {} on {})", c.name,
                        c.pid, c.name, v->pid, v->host);
          if (realtime()) {
            deaths.push_back(c.name + " impersonated by pid " + std::to_string(v->pid));
          } else {
            ++problems;
          }
        }
      }
      if (v == nullptr || v->status_age_s < 0) {
        if (now - start > startup) {
          spdlog::error("{} never published ComponentStatus within {:.0f} s", c.name,
                        startup.count());
          ++problems;
        }
      } else if (v->state == monitor::State::kMissing && !SilenceScheduled(c.name, now) &&
                 now >= silence_grace_until) {
        if (realtime()) {
          // Realtime: the others go on; it fails the launch at the end, and is said once.
          if (silent.insert(c.name).second) {
            spdlog::error(
                "{} stopped publishing ComponentStatus ({:.1f} s since the last): "
                "frozen or starved; the flight goes on",
                c.name, v->status_age_s);
            deaths.push_back(c.name + " stopped publishing ComponentStatus");
          }
        } else {
          spdlog::error("{} stopped publishing ComponentStatus ({:.1f} s since the last)", c.name,
                        v->status_age_s);
          ++problems;
        }
      } else if (v->state != monitor::State::kMissing && silent.erase(c.name)) {
        spdlog::info("{} is heard again", c.name);
      }
    }
    return problems;
  }

  // The components of the other hosts, through their ComponentStatus: discovered within the
  // peer timeout, and publishing until they stop.
  int CheckRemote(const monitor::Snapshot& s, Clock::time_point now) {
    int problems = 0;
    const config::HostConfig& me = plan.me();
    for (const auto& c : plan.remote) {
      const auto* v = Find(s, c);
      if (v == nullptr || v->status_age_s < 0) {
        if (now - start > std::chrono::duration<double>(plan.peer_timeout_s)) {
          const std::string& h = plan.deployment.placement.at(c);
          spdlog::error(
              "{} was not discovered within {:.0f} s: start that host's part there "
              "(shipland launch {} --deploy {} --host {}), or check the network and the "
              "discovery ({})",
              plan.Where(c), plan.peer_timeout_s, request.scenario, request.deploy, h,
              me.discovery.kind == config::DiscoveryConfig::Kind::kServer
                  ? fmt::format("discovery server at {}:{}", plan.server_address,
                                me.discovery.server_port)
                  : std::string("multicast on the hosts' network"));
          ++problems;
        }
        continue;
      }
      if (discovered.insert(c).second) spdlog::info("discovered {}", plan.Where(c));
      // Another host's silence may be the network's: warn, and give up only after the peer
      // timeout (a link that comes back brings the streams back without a restart).
      if (v->state == monitor::State::kStopped || v->status_age_s <= request.status_timeout_s) {
        if (silent.erase(c)) spdlog::info("{} is heard again", plan.Where(c));
        continue;
      }
      if (now < silence_grace_until) continue;  // this launch was not running: catching up
      if (silent.insert(c).second) {
        spdlog::warn("no ComponentStatus from {} for {:.1f} s: is the link to {} down?",
                     plan.Where(c), v->status_age_s, plan.deployment.placement.at(c));
      }
      if (v->status_age_s > plan.peer_timeout_s) {
        spdlog::error("{} has been silent for {:.0f} s (the peer timeout)", plan.Where(c),
                      v->status_age_s);
        ++problems;
      }
    }
    return problems;
  }

  // Every process of the run must have read the scenario this launch read.
  int CheckScenarios(const monitor::Snapshot& s) {
    int problems = 0;
    for (const auto& v : s.components) {
      if (v.scenario_digest.empty() || v.scenario_digest == plan.scenario.digest) continue;
      if (!mismatched.insert(v.name).second) continue;
      spdlog::error(
          "{} on {} read a different scenario (digest {}) from the one this launch read ({}, "
          "digest {}): every host must run the same scenario file",
          v.name, v.host, v.scenario_digest, request.scenario, plan.scenario.digest);
      ++problems;
    }
    return problems;
  }

  // The components are done; the recorder ends by itself once it has the last step. False
  // (logged) when it failed.
  bool AwaitRecorder() {
    Child* recorder = nullptr;
    for (auto& c : procs.children()) {
      if (c.name == sim::topology::kRecorder) recorder = &c;
    }
    const auto rec_by = Clock::now() + std::chrono::seconds(15);
    while (recorder != nullptr && !recorder->exited && Clock::now() < rec_by) {
      for (Child* c : procs.Poll()) {
        if (c == recorder && !Succeeded(c->status)) {
          spdlog::error("recorder {}{} (see {})", DescribeExit(c->status), LastErrorOf(*c),
                        c->log_path);
          return false;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (recorder != nullptr && !recorder->exited) {
      spdlog::warn("the recorder had not seen the last step after 15 s: stopping it");
      procs.Stop(*recorder, std::chrono::milliseconds(5000));
    }
    return true;
  }

  // The discovery server outlives this host's part until the other hosts' components stop
  // (they may still be discovering each other through it).
  void KeepServerForOthers(const std::atomic<bool>& interrupted) {
    for (auto& c : procs.children()) {
      if (c.name != "discovery_server" || c.exited) continue;
      const auto by = Clock::now() + std::chrono::duration<double>(plan.peer_timeout_s);
      auto others_done = [&] {
        const monitor::Snapshot s = Now();
        for (const auto& r : plan.remote) {
          const auto* v = Find(s, r);
          if (v != nullptr && v->status_age_s >= 0 && v->state != monitor::State::kStopped &&
              v->status_age_s < request.status_timeout_s) {
            return false;
          }
        }
        return true;
      };
      if (!others_done()) spdlog::info("keeping the discovery server until the other hosts stop");
      while (!others_done() && Clock::now() < by && !interrupted.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      procs.Stop(c, std::chrono::milliseconds(3000));
    }
  }
};

Supervisor::Supervisor(const Plan& plan, const Request& request, int domain, std::string bin)
    : impl_(std::make_unique<Impl>(plan, request, domain, std::move(bin))) {}

Supervisor::~Supervisor() {
  impl_->procs.StopAll(std::chrono::milliseconds(3000));
  impl_->status.reset();
  impl_->landing.reset();
}

int Supervisor::Run(const std::atomic<bool>& interrupted, bool show_progress) {
  Impl& m = *impl_;
  std::vector<std::string> expected = sim::topology::RoleNames();
  m.statuses =
      std::make_unique<monitor::StatusAggregator>(expected, 5.0, m.request.status_timeout_s);
  m.participant = std::make_unique<dds::Participant>(m.domain, dds::DefaultQosFile(),
                                                     topics::kParticipantProfile);
  m.landing = std::make_unique<dds::Reader<msg::LandingStatusPubSubType>>(
      *m.participant, topics::kLandingStatus,
      topics::StepProfile(topics::StepEndpoint::kReader, m.plan.mode), nullptr, nullptr,
      dds::MakeStepGate<msg::LandingStatus>(topics::kLandingStatus, m.plan.scenario.scenario,
                                            dds::StepRule::kAny),
      m.plan.mode == sim::TimingMode::kLockstep
          ? 0.0
          : sim::StepDeadlineS(m.plan.scenario.scenario.failsafe,
                               m.plan.scenario.scenario.sim.control_dt_s));
  monitor::StatusAggregator* agg = m.statuses.get();
  m.status = std::make_unique<dds::Reader<msg::ComponentStatusPubSubType>>(
      *m.participant, topics::kComponentStatus, topics::kStatusReaderProfile,
      [agg](const dds::Received<msg::ComponentStatus>& r) {
        agg->Add(r.sample, r.receive_steady_ns);
      });
  // Metrics for dashboards, when the scenario asks for them (monitoring.metrics_port).
  const auto& mon = m.plan.scenario.monitoring;
  if (mon.metrics_port > 0) {
    m.metrics = std::make_unique<monitor::MetricsExporter>(mon.metrics_bind, mon.metrics_port);
    spdlog::info("metrics on http://{}:{}/metrics", mon.metrics_bind, mon.metrics_port);
  }
  m.applied.assign(m.plan.faults.size(), false);
  m.ended.assign(m.plan.faults.size(), false);
  if (!m.plan.faults.empty()) {
    m.fault_writer = std::make_unique<dds::Writer<msg::FaultEventPubSubType>>(
        *m.participant, topics::kFaultEvent, topics::kFaultWriterProfile);
    for (const auto& f : m.plan.faults)
      spdlog::info("fault scheduled: {} ({})", f.Describe(), f.where);
  }
  if (const std::string why = CheckNiceIncrement(m.request.nice_increment); !why.empty()) {
    spdlog::warn(
        "the processes run at the launcher's priority: changing the niceness by {} needs root "
        "or CAP_SYS_NICE ({}); other work on this machine can starve them (--nice 0 says this "
        "is intended)",
        m.request.nice_increment, why);
  } else {
    m.procs.SetNiceIncrement(m.request.nice_increment);
  }
  m.start = Clock::now();
  if (!m.StartAll()) {
    m.procs.StopAll(std::chrono::milliseconds(3000));
    return 1;
  }
  const std::size_t local_components =
      m.plan.local.size() - (m.plan.record_here ? std::size_t{1} : std::size_t{0});
  std::size_t components_done = 0;
  int failures = 0;
  auto next_metrics = Clock::now();
  auto last_turn = Clock::now();
  Progress progress("launch", m.plan.steps, show_progress);
  while (components_done < local_components) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!m.plan.faults.empty()) m.ApplyFaults(Clock::now());
    if (interrupted.load()) {
      m.ThawAll();
      spdlog::warn("interrupted: stopping every component");
      m.procs.StopAll(std::chrono::milliseconds(3000));
      return 130;
    }
    failures += m.CheckExits(&components_done);
    if (failures > 0) break;
    const auto now = Clock::now();
    if (now - last_turn > std::chrono::milliseconds(500)) {
      // The launch itself did not run for a while (stopped, starved of CPU): the statuses it has
      // not read yet are not the components' silence. It judges silence again once it has had
      // as long again, and a second, to catch up (tests/integration/launch_stalled.sh).
      m.silence_grace_until = now + (now - last_turn) + std::chrono::seconds(1);
    }
    last_turn = now;
    const monitor::Snapshot s = m.Now();
    failures += m.CheckLocal(s, now) + m.CheckRemote(s, now) + m.CheckScenarios(s);
    if (failures > 0) break;
    if (m.metrics && now >= next_metrics) {
      next_metrics += std::chrono::seconds(1);
      m.metrics->Update(m.statuses->Take(dds::SteadyNowNs(), true));
    }
    if (const auto l = m.landing->mailbox().Latest()) {
      progress.Update(static_cast<std::int64_t>(l->sample.stamp().seq()));
    }
  }
  m.ThawAll();
  if (failures > 0) {
    m.procs.StopAll(std::chrono::milliseconds(3000));
    spdlog::error("launch failed: {} problem(s); every process is stopped", failures);
    return 1;
  }
  progress.Finish();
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
