#include "shipland/launch/supervisor.hpp"

#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <chrono>
#include <map>
#include <set>
#include <thread>

#include "ShiplandTypesPubSubTypes.h"
#include "shipland/dds/clock.hpp"
#include "shipland/dds/endpoints.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/topics.hpp"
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
        procs.Poll();
        if (c.exited) {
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
        while (!heard() && !c.exited && Clock::now() < by) {
          procs.Poll();
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        if (c.exited || !heard()) {
          spdlog::error("the recorder did not start{} (see {})", LastErrorOf(c), c.log_path);
          return false;
        }
      }
    }
    return true;
  }

  // Problems of the processes that exited since the last call; counts components done.
  int CheckExits(std::size_t* components_done) {
    int problems = 0;
    for (Child* c : procs.Poll()) {
      const bool ok = Succeeded(c->status);
      if (c->name == sim::topology::kRecorder) {
        if (!ok) {
          spdlog::error("recorder {}{} (see {})", DescribeExit(c->status), LastErrorOf(*c),
                        c->log_path);
          ++problems;
        }
      } else if (c->name == "discovery_server") {
        spdlog::error("the discovery server {} (see {})", DescribeExit(c->status), c->log_path);
        ++problems;
      } else if (ok) {
        ++*components_done;
      } else {
        spdlog::error("{} {}{} (see {})", c->name, DescribeExit(c->status), LastErrorOf(*c),
                      c->log_path);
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
      if (c.exited || c.name == sim::topology::kRecorder || c.name == "discovery_server") continue;
      const auto* v = Find(s, c.name);
      if (v == nullptr || v->status_age_s < 0) {
        if (now - start > startup) {
          spdlog::error("{} never published ComponentStatus within {:.0f} s", c.name,
                        startup.count());
          ++problems;
        }
      } else if (v->state == "missing") {
        spdlog::error("{} stopped publishing ComponentStatus ({:.1f} s since the last)", c.name,
                      v->status_age_s);
        ++problems;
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
      if (v->state == "stopped" || v->status_age_s <= request.status_timeout_s) {
        if (silent.erase(c)) spdlog::info("{} is heard again", plan.Where(c));
        continue;
      }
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
          if (v != nullptr && v->status_age_s >= 0 && v->state != "stopped" &&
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
      *m.participant, topics::kLandingStatus, topics::StepReaderProfile(m.plan.mode));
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
  Progress progress("launch", m.plan.steps, show_progress);
  while (components_done < local_components) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (interrupted.load()) {
      spdlog::warn("interrupted: stopping every component");
      m.procs.StopAll(std::chrono::milliseconds(3000));
      return 130;
    }
    failures += m.CheckExits(&components_done);
    if (failures > 0) break;
    const auto now = Clock::now();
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
  if (failures > 0) {
    m.procs.StopAll(std::chrono::milliseconds(3000));
    spdlog::error("launch failed: {} problem(s); every process is stopped", failures);
    return 1;
  }
  progress.Finish();
  if (!m.AwaitRecorder()) return 1;
  m.KeepServerForOthers(interrupted);
  return 0;
}

}  // namespace shipland::launch
