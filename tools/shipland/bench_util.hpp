// What the parts of `shipland bench` share: the children they run to their end, and the files
// they read and write.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "shipland/launch/process.hpp"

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

}  // namespace shipland::tools
