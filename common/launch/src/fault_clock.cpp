#include "shipland/launch/fault_clock.hpp"

namespace shipland::launch {

FaultClock::FaultClock(std::vector<config::FaultSpec> faults,
                       const std::function<bool(const config::FaultSpec&)>& applies_here)
    : faults_(std::move(faults)),
      here_(faults_.size()),
      begun_(faults_.size(), false),
      ended_(faults_.size(), false) {
  for (std::size_t i = 0; i < faults_.size(); ++i) here_[i] = applies_here(faults_[i]);
}

std::vector<FaultClock::Due> FaultClock::Advance(double t) {
  std::vector<Due> due;
  if (t < 0) return due;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (!here_[i]) continue;
    const config::FaultSpec& f = faults_[i];
    if (!begun_[i] && t >= f.at_s) {
      begun_[i] = true;
      due.push_back({i, true});
    }
    if (begun_[i] && !ended_[i] && f.kind != config::FaultSpec::Kind::kKill &&
        t >= f.at_s + f.duration_s) {
      ended_[i] = true;
      due.push_back({i, false});
    }
  }
  return due;
}

}  // namespace shipland::launch
