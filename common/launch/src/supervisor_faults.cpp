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

void Supervisor::Impl::ApplyFaults(Clock::time_point now) {
  if (const auto l = landing->mailbox().Latest(); l && !run_t0) {
    run_t0 = now - std::chrono::duration_cast<Clock::duration>(
                       std::chrono::duration<double>(l->sample.stamp().sim_time_s()));
  }
  const double t = RunTime(now);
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
    Child* c = LocalChild(f.target);
    if (c == nullptr) {
      Announce(i, f, t, "not applied: " + f.target + " is not running");
    } else if (f.kind == K::kKill) {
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

void Supervisor::Impl::End(std::size_t i, const config::FaultSpec& f, double t,
                           Clock::time_point now) {
  if (f.kind != config::FaultSpec::Kind::kFreeze) {
    Announce(i, f, t, "ends");
    return;
  }
  if (Child* c = LocalChild(f.target)) {
    ::kill(c->pid, SIGCONT);
    Announce(i, f, t, fmt::format("SIGCONT pid {}", c->pid));
  }
  frozen.erase(f.target);
  thawed_at[f.target] = now;
}

void Supervisor::Impl::ThawAll() {
  for (const auto& name : frozen) {
    if (Child* c = LocalChild(name)) ::kill(c->pid, SIGCONT);
  }
  frozen.clear();
}

}  // namespace shipland::launch
