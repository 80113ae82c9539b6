// The fault schedule as this host applies it: signals, second writers, announcements.
#include "supervisor_impl.hpp"

#include "shipland/dds/idl_bounds.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <thread>

namespace shipland::launch {

namespace topics = shipland::dds::topics;

void Supervisor::Impl::Announce(std::size_t i, const config::FaultSpec& f, double t,
                                const std::string& detail) {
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
  e.detail(detail.substr(0, dds::kFaultDetailChars));
  fault_writer->Publish(e);
}

double Supervisor::Impl::ScheduleTime(Clock::time_point now) {
  const auto l = landing->mailbox().Latest();
  if (!realtime()) return l ? l->sample.stamp().sim_time_s() : -1.0;
  if (l && !run_t0) {
    run_t0 = now - std::chrono::duration_cast<Clock::duration>(
                       std::chrono::duration<double>(l->sample.stamp().sim_time_s()));
  }
  return RunTime(now);
}

std::string Supervisor::Impl::ProcessOfTarget(const std::string& target) {
  const auto [component, instance] = sim::topology::SplitInstanceName(target);
  if (!plan.scenario.standby.Has(component)) return target;
  int active = 0;
  for (const auto& c : Now().components) {
    if (c.role == "active") {
      const auto [name, i] = sim::topology::SplitInstanceName(c.name);
      if (name == component) active = i;
    }
  }
  return sim::topology::InstanceName(component, instance == 0 ? active : 1 - active);
}

void Supervisor::Impl::ApplyFaults(Clock::time_point now) {
  const double t = ScheduleTime(now);
  for (const FaultClock::Due& d : fault_clock->Advance(t)) {
    const config::FaultSpec& f = fault_clock->fault(d.index);
    if (d.begins) {
      Begin(d.index, f, t);
    } else {
      End(d.index, f, t, now);
    }
  }
}

void Supervisor::Impl::Begin(std::size_t i, const config::FaultSpec& f, double t) {
  using K = config::FaultSpec::Kind;
  if (f.kind == K::kFreeze || f.kind == K::kKill) {
    const std::string process = ProcessOfTarget(f.target);
    const auto [component, instance] = sim::topology::SplitInstanceName(f.target);
    const std::string which =
        !plan.scenario.standby.Has(component)
            ? std::string()
            : fmt::format(" ({}, {})", process,
                          instance == 0 ? "the active instance" : "the standby");
    Child* c = LocalChild(process);
    if (c == nullptr) {
      Announce(i, f, t, "not applied: " + process + " is not running");
    } else if (f.kind == K::kKill) {
      killed_by_schedule.insert(process);
      ::kill(c->pid, SIGKILL);
      Announce(i, f, t, fmt::format("SIGKILL pid {}{}", c->pid, which));
    } else {
      frozen.insert(process);
      frozen_as[i] = process;
      ::kill(c->pid, SIGSTOP);
      Announce(i, f, t, fmt::format("SIGSTOP pid {}{}", c->pid, which));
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

void Supervisor::Impl::End(std::size_t i, const config::FaultSpec& f, double t,
                           Clock::time_point now) {
  if (f.kind != config::FaultSpec::Kind::kFreeze) {
    Announce(i, f, t, "ends");
    return;
  }
  // The process the freeze stopped (the active instance then, which may be the standby now).
  const auto it = frozen_as.find(i);
  const std::string process = it != frozen_as.end() ? it->second : f.target;
  if (Child* c = LocalChild(process)) {
    ::kill(c->pid, SIGCONT);
    Announce(i, f, t, fmt::format("SIGCONT pid {}", c->pid));
  }
  frozen.erase(process);
  thawed_at[process] = now;
}

void Supervisor::Impl::ThawAll() {
  for (const auto& name : frozen) {
    if (Child* c = LocalChild(name)) ::kill(c->pid, SIGCONT);
  }
  frozen.clear();
}

}  // namespace shipland::launch
