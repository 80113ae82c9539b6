// When the faults of a schedule act: each begins once, at its at_s of run time, and (but for a
// kill) ends once, at_s + duration_s later. Pure: the launch feeds it its run time and carries
// out what is due (signals, a second writer, the announcements).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "shipland/config/scenario_config.hpp"

namespace shipland::launch {

class FaultClock {
 public:
  // The schedule, with which of its faults this host applies (a freeze or a kill of a
  // component on another host is that host's launch's).
  FaultClock(std::vector<config::FaultSpec> faults,
             const std::function<bool(const config::FaultSpec&)>& applies_here);
  struct Due {
    std::size_t index;  // in the schedule
    bool begins;        // else it ends
  };
  // What is due at run time t (seconds; < 0 before the run's time is known: nothing), in
  // schedule order, a fault's end after its beginning; each only once.
  std::vector<Due> Advance(double run_time_s);
  const config::FaultSpec& fault(std::size_t index) const { return faults_[index]; }
  bool empty() const { return faults_.empty(); }

 private:
  std::vector<config::FaultSpec> faults_;
  std::vector<bool> here_, begun_, ended_;
};

}  // namespace shipland::launch
