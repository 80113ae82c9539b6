// The failovers of a recording, for the fault report (failovers.cpp): each reader's change of
// instance, its cause, and the changes of one cause grouped as one event.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "shipland/recording/reader.hpp"

namespace shipland::recording {

// One reader's change of instance, as its statuses show it (each status carries the latest).
struct ReaderSwitch {
  std::string consumer, topic, component;
  int from = 0, to = 0;
  std::int64_t first_seq = 0;  // the first step it took from the new instance
  std::int64_t last_seq = -1;  // the last step it took from the old one
};

// A scheduled kill or freeze of a component with a standby, and the instance it hit.
struct InstanceFault {
  std::int64_t index = 0;  // in the fault schedule
  std::string kind, component;
  int instance = 0;
  std::int64_t step = 0;  // the step of its scheduled time
};

// The switches of a recording's readers (from their statuses), and the kills and freezes of its
// fault events (the launch names the instance hit in their detail).
std::vector<ReaderSwitch> ReaderSwitches(const RecordingReader& rec);
std::vector<InstanceFault> InstanceFaults(const RecordingReader& rec, double dt_s);

// Every failover: the readers' switches of one component's topics to one instance for one
// cause (the scheduled kill or freeze of the instance they left, within a second of steps
// before the switch; or none: it was late), within a second of steps of each other, as one
// event (docs/standby.md, summary.json `failovers`); dt_s the control period. A reader that
// changed over early because its instance was late is its own event and does not hide the
// failover a kill causes.
nlohmann::json GroupFailovers(std::vector<ReaderSwitch> switches,
                              const std::vector<InstanceFault>& faults, double dt_s);
// GroupFailovers of a recording.
nlohmann::json Failovers(const RecordingReader& rec, double dt_s);

}  // namespace shipland::recording
