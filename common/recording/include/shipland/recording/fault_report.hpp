// What a run's faults did, from its recording: for each fault of the schedule (the
// fault_event table) the mode transitions it caused, the time to detect it and to recover,
// the time in each flight mode, the lowest clearance above the deck and the vehicle's own hold;
// and the samples every reader refused, per reason. `shipland launch` writes it into
// summary.json ("faults", "refused") and prints it.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace shipland::recording {

// Throws RecordingError for a file that is not a recording.
nlohmann::json FaultReport(const std::string& recording_path);

// The report as lines for people (one per fault, then the refusals).
std::string FaultReportText(const nlohmann::json& report);

}  // namespace shipland::recording
