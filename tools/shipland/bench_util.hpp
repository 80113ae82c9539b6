// What the parts of `shipland bench` share: the children they run to their end, and the files
// they read and write.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "shipland/launch/process.hpp"
#include "shipland/monitor/run_figures.hpp"
#include "shipland/recording/reader.hpp"

namespace shipland::tools {

// argv with more appended (the security options of every part).
std::vector<std::string> With(std::vector<std::string> argv, const std::vector<std::string>& more);
// Runs a child to its end (or kills it after timeout_s); its exit status as waitpid gives it
// (-1 when it was stopped).
int RunToEnd(launch::ProcessSet& procs, const std::string& name,
             const std::vector<std::string>& argv, const std::string& log, double timeout_s);
bool Succeeded(int status);
std::string ReadFile(const std::string& path);
double Median(std::vector<double> v);
// The scenario with another horizon, written into dir as scenario.yaml (file paths in it made
// absolute, as they were relative to the original); its path.
std::string ScenarioWithHorizon(const std::string& scenario, double horizon_s,
                                const std::filesystem::path& dir);
// The same with the lockstep loop's wait (scenario_wait.yaml): loop (timing.step_on), listener,
// or spin:N (the loop, spinning N us before it blocks: timing.spin_us).
std::string ScenarioWithWait(const std::string& scenario, const std::string& wait,
                             const std::filesystem::path& dir);
// The lockstep loop's critical path from its recording, each as {p50_us, p99_us} over the
// steps: a step (command n-1 published to command n published), the plant's hop and step
// (command n-1 to state n), the controller's (state n to command n), the observer's beside them
// (command n-1 to estimate n-1, which carries the prediction of step n) and how long before
// state n that estimate was there (negative: the controller waited for it); and each
// component's wake-ups of its loop thread per step (its final ComponentStatus).
nlohmann::json LockstepCriticalPath(const std::string& recording);

// The recording's statuses as the run's figures take them (monitor/run_figures.hpp).
std::vector<monitor::RecordedStatus> Recorded(const std::vector<recording::StatusRow>& rows);

}  // namespace shipland::tools
