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
    } else if (Restart(*c, what)) {
      continue;  // the new process is counted when it ends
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

// standby.restart: a component's dead process started again with --rejoin (it takes the other
// instance's state and is its standby); false where the component does not restart, or this
// process has been restarted kMaxRestarts times.
bool Supervisor::Impl::Restart(const Child& dead, const std::string& what) {
  const auto [component, instance] = sim::topology::SplitInstanceName(dead.name);
  const auto spec = specs.find(dead.name);
  if (!plan.scenario.standby.Restarts(component) || spec == specs.end()) return false;
  const Clock::time_point now = Clock::now();
  const double at_s = ScheduleTime(now);
  if (at_s >= plan.scenario.scenario.sim.horizon_s - 0.5) {
    spdlog::warn("{}; not restarted: the run ends in {:.2f} s", what,
                 plan.scenario.scenario.sim.horizon_s - at_s);
    return false;
  }
  int& n = restarts_of[dead.name];
  if (n >= kMaxRestarts) {
    spdlog::error("{}: restarted {} times already: not again", what, n);
    return false;
  }
  ++n;
  std::vector<std::string> argv = spec->second.argv;
  if (std::find(argv.begin(), argv.end(), "--rejoin") == argv.end()) argv.push_back("--rejoin");
  // The run's start (a second early: run_t0 is when step 0 was seen), for its readers' lead.
  const Clock::time_point t0 = (run_t0 ? *run_t0 : start) - std::chrono::seconds(1);
  argv.insert(
      argv.end(),
      {"--run-start",
       std::to_string(
           std::chrono::duration_cast<std::chrono::nanoseconds>(t0.time_since_epoch()).count())});
  std::string log = spec->second.log_path;
  log.insert(log.size() - 4, ".restart" + std::to_string(n));  // NAME.restart1.log
  const int old_pid = dead.pid;
  const Child& c = procs.Start(dead.name, argv, log);
  dead_pids[dead.name].insert(old_pid);
  killed_by_schedule.erase(dead.name);  // the schedule's kill was of the one that died
  frozen.erase(dead.name);
  spdlog::warn(
      "{}; restarted (standby.restart, {} of at most {}) as pid {}, to rejoin as the "
      "standby (see {})",
      what, n, kMaxRestarts, c.pid, log);
  return true;
}

int Supervisor::Impl::CheckLocal(const monitor::Snapshot& s, Clock::time_point now) {
  std::vector<LivenessJudge::Local> children;
  for (const auto& c : procs.children()) {
    if (c.exited || c.name == sim::topology::kRecorder || c.name == "discovery_server" ||
        c.name.rfind("second_writer_", 0) == 0) {
      continue;
    }
    // A restarted process: the dead ones' statuses until its own come (not impostors, and
    // their age is not its silence).
    const monitor::ComponentView* v = Find(s, c.name);
    const auto dead = dead_pids.find(c.name);
    const bool waiting = v != nullptr && dead != dead_pids.end() && dead->second.count(v->pid) > 0;
    children.push_back(
        {c.name, c.pid, SilenceScheduled(c.name, now) || waiting, waiting ? v->pid : 0});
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
