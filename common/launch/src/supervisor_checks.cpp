// What the supervisor checks each turn: exits, the liveness judge's findings, the scenarios.
#include "supervisor_impl.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <thread>

namespace shipland::launch {

namespace topics = shipland::dds::topics;

int Supervisor::Impl::CheckExits(std::size_t* components_done) {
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

int Supervisor::Impl::CheckLocal(const monitor::Snapshot& s, Clock::time_point now) {
  std::vector<LivenessJudge::Local> children;
  for (const auto& c : procs.children()) {
    if (c.exited || c.name == sim::topology::kRecorder || c.name == "discovery_server" ||
        c.name.rfind("second_writer_", 0) == 0) {
      continue;
    }
    children.push_back({c.name, c.pid, SilenceScheduled(c.name, now)});
  }
  int problems = 0;
  for (const Finding& f : judge->JudgeLocal(s, children, SinceStart(now), Judging(now))) {
    problems += ActOnLocal(f);
  }
  return problems;
}

int Supervisor::Impl::ActOnLocal(const Finding& f) {
  using K = Finding::Kind;
  switch (f.kind) {
    case K::kImpersonated:
      spdlog::error("{} (pid {}) is not the process reporting as {} (pid {} on {})", f.component,
                    PidOf(f.component), f.component, f.pid, f.host);
      if (!realtime()) return 1;
      deaths.push_back(f.component + " impersonated by pid " + std::to_string(f.pid));
      return 0;
    case K::kNeverStarted:
      spdlog::error("{} never published ComponentStatus within {:.0f} s", f.component,
                    judge_settings.startup_s);
      return 1;
    case K::kSilent:
      if (!realtime()) {
        spdlog::error("{} stopped publishing ComponentStatus ({:.1f} s since the last)",
                      f.component, f.age_s);
        return 1;
      }
      // Realtime: the others go on; it fails the launch at the end, and is said once.
      spdlog::error(
          "{} stopped publishing ComponentStatus ({:.1f} s since the last): frozen or starved; "
          "the flight goes on",
          f.component, f.age_s);
      deaths.push_back(f.component + " stopped publishing ComponentStatus");
      return 0;
    case K::kHeardAgain:
      spdlog::info("{} is heard again", f.component);
      return 0;
    default:
      return 0;
  }
}

int Supervisor::Impl::CheckRemote(const monitor::Snapshot& s, Clock::time_point now) {
  int problems = 0;
  for (const Finding& f : judge->JudgeRemote(s, plan.remote, SinceStart(now), Judging(now))) {
    problems += ActOnRemote(f);
  }
  return problems;
}

int Supervisor::Impl::ActOnRemote(const Finding& f) {
  using K = Finding::Kind;
  const std::string& c = f.component;
  switch (f.kind) {
    case K::kNotDiscovered: {
      const config::HostConfig& me = plan.me();
      spdlog::error(
          "{} was not discovered within {:.0f} s: start that host's part there "
          "(shipland launch {} --deploy {} --host {}), or check the network and the "
          "discovery ({})",
          plan.Where(c), plan.peer_timeout_s, request.scenario, request.deploy,
          plan.deployment.placement.at(c),
          me.discovery.kind == config::DiscoveryConfig::Kind::kServer
              ? fmt::format("discovery server at {}:{}", plan.server_address,
                            me.discovery.server_port)
              : std::string("multicast on the hosts' network"));
      return 1;
    }
    case K::kDiscovered:
      spdlog::info("discovered {}", plan.Where(c));
      return 0;
    case K::kHeardAgain:
      spdlog::info("{} is heard again", plan.Where(c));
      return 0;
    case K::kRemoteQuiet:
      spdlog::warn("no ComponentStatus from {} for {:.1f} s: is the link to {} down?",
                   plan.Where(c), f.age_s, plan.deployment.placement.at(c));
      return 0;
    case K::kRemoteLost:
      spdlog::error("{} has been silent for {:.0f} s (the peer timeout)", plan.Where(c), f.age_s);
      return 1;
    default:
      return 0;
  }
}

int Supervisor::Impl::CheckScenarios(const monitor::Snapshot& s) {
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

}  // namespace shipland::launch
