// A component's ComponentStatus: its state as its inputs show it, its endpoints' counters, its
// summary figures; published when it starts, once a second on a thread of its own while it
// runs, and when it stops.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "shipland/components/ports.hpp"
#include "shipland/dds/status_reporter.hpp"

namespace shipland::components {

class StatusBoard {
 public:
  StatusBoard(const std::string& name, const Ports& ports, dds::Transport& transport,
              const std::string& host, const std::string& digest, std::uint16_t instance,
              bool clocks_synchronised);
  ~StatusBoard();
  StatusBoard(const StatusBoard&) = delete;
  StatusBoard& operator=(const StatusBoard&) = delete;

  // STARTING now, then RUNNING (or STARTING, DEGRADED, as the inputs show) once a second.
  void Start();
  // A summary figure (name with its unit) carried in every status from now on; at most twelve
  // (dds::kMaxFigures): throws std::logic_error for a thirteenth.
  void SetFigure(const std::string& name, double value);
  // The deadline-miss totals as they are now (the last step): a writer that has finished
  // misses every deadline after it, which is not a miss of the run. Reported from here on.
  void FreezeCounts();
  // The thread stopped, STOPPED published and acknowledged (up to 1 s).
  void Stop();

 private:
  void Loop();
  void Publish(msg::ComponentState state);
  // Its outputs, inputs and figures; the state as the inputs show it (RUNNING: STARTING until
  // every input was heard, DEGRADED while one is silent).
  void Fill(msg::ComponentState state, msg::ComponentStatus& s);

  std::string name_;
  const Ports& ports_;
  bool clocks_synchronised_;
  std::unique_ptr<dds::StatusReporter> reporter_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::atomic<bool> counts_frozen_{false};
  std::vector<std::uint32_t> frozen_requested_;
  std::uint32_t frozen_offered_ = 0;
  std::mutex figures_mutex_;
  std::vector<std::pair<std::string, double>> figures_;
};

}  // namespace shipland::components
