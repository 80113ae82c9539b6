// Starting and ending: the processes in order, the recorder's last step, the discovery server.
#include "supervisor_impl.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <thread>

namespace shipland::launch {

namespace topics = shipland::dds::topics;

bool Supervisor::Impl::StartAll() {
  for (const ProcessSpec& spec : Processes(plan, request, domain, bin)) {
    specs[spec.name] = spec;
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

bool Supervisor::Impl::AwaitRecorder() {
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

void Supervisor::Impl::KeepServerForOthers(const std::atomic<bool>& interrupted) {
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

}  // namespace shipland::launch
