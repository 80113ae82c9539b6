// Opt-in real-time scheduling of a component process (scenario key realtime.components.<name>):
// applied to the main thread before the DDS participant exists, so that every thread created
// after it (the middleware's receive and event threads, the status thread) inherits the policy,
// the priority and the CPU set, as ros2_control and PX4 set up their loops on Linux.
#include "shipland/components/realtime.hpp"

#include <malloc.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include <fmt/format.h>

namespace shipland::components {

namespace {

std::string Errno() {
  return std::strerror(errno);
}

std::string CpuList(const std::vector<int>& cpus) {
  std::string out;
  for (int c : cpus) out += (out.empty() ? "" : ", ") + std::to_string(c);
  return "[" + out + "]";
}

std::string Limit(int resource) {
  rlimit r{};
  if (getrlimit(resource, &r) != 0) return "unknown";
  return r.rlim_cur == RLIM_INFINITY ? "unlimited" : std::to_string(r.rlim_cur);
}

// Touches kib KiB of stack and of heap, so that their page faults come now, not in the loop;
// with the heap's trimming off, the touched heap stays mapped for the loop's allocations.
void Prefault(int kib) {
  const std::size_t bytes = static_cast<std::size_t>(kib) * 1024;
  std::vector<char> heap(bytes);
  for (std::size_t i = 0; i < bytes; i += 4096) heap[i] = 1;
  constexpr std::size_t kStackChunk = 64 * 1024;
  volatile char stack[kStackChunk];
  for (std::size_t i = 0; i < kStackChunk && i < bytes; i += 4096) stack[i] = 1;
}

}  // namespace

std::vector<std::string> ApplyRealtime(const std::string& key, const config::RealtimeSchedConfig& c,
                                       std::vector<std::string>* applied) {
  std::vector<std::string> refused;
  if (!c.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int cpu : c.cpus) CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof(set), &set) != 0) {
      refused.push_back(fmt::format("{}.cpus {}: {} ({} CPUs online here, 0 to {})", key,
                                    CpuList(c.cpus), Errno(), sysconf(_SC_NPROCESSORS_ONLN),
                                    sysconf(_SC_NPROCESSORS_ONLN) - 1));
    } else if (applied != nullptr) {
      applied->push_back("CPUs " + CpuList(c.cpus));
    }
  }
  if (c.lock_memory) {
    // Freed memory stays with the process (no trimming, no separate mappings), locked with it.
    mallopt(M_TRIM_THRESHOLD, -1);
    mallopt(M_MMAP_MAX, 0);
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      refused.push_back(fmt::format(
          "{}.lock_memory: mlockall: {} (needs root, CAP_IPC_LOCK or a larger RLIMIT_MEMLOCK; "
          "`ulimit -l` is {} KiB here)",
          key, Errno(), Limit(RLIMIT_MEMLOCK)));
    } else if (applied != nullptr) {
      applied->push_back("memory locked");
    }
  }
  if (c.prefault_kib > 0) {
    Prefault(c.prefault_kib);
    if (applied != nullptr) applied->push_back(fmt::format("{} KiB prefaulted", c.prefault_kib));
  }
  if (c.priority > 0) {
    sched_param p{};
    p.sched_priority = c.priority;
    if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
      refused.push_back(fmt::format(
          "{}.priority {}: SCHED_FIFO refused: {} (needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO "
          "of at least {}; `ulimit -r` is {} here)",
          key, c.priority, Errno(), c.priority, Limit(RLIMIT_RTPRIO)));
    } else if (applied != nullptr) {
      applied->push_back(fmt::format("SCHED_FIFO priority {}", c.priority));
    }
  }
  return refused;
}

}  // namespace shipland::components
