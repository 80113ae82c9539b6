// Carries out a launch plan on this host: starts its processes (discovery server, recorder,
// components), watches them until the components are done and the recorder has its last step,
// and stops everything on the first failure or on an interrupt. Liveness comes from the same
// status aggregation as `shipland monitor` (monitor::StatusAggregator): one implementation.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "shipland/launch/plan.hpp"

namespace shipland::launch {

class Supervisor {
 public:
  // bin_dir holds the component executables and shipland itself.
  Supervisor(const Plan& plan, const Request& request, int domain, std::string bin_dir);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // 0 when every local process finished well; 1 after a failure (each problem logged with
  // the process, what happened and its last error line); 130 when interrupted. Every process
  // it started has stopped when it returns.
  int Run(const std::atomic<bool>& interrupted, bool show_progress);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace shipland::launch
