// The subcommands of `shipland`. Each registers its options on the parent app and returns the
// action to run once the command line has been parsed.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace shipland::tools {

using Action = std::function<int()>;

Action AddSimCommand(CLI::App& app);
Action AddPlotCommand(CLI::App& app);
Action AddRecordCommand(CLI::App& app);
Action AddExportCommand(CLI::App& app);
Action AddLaunchCommand(CLI::App& app);
Action AddCompareCommand(CLI::App& app);
Action AddMonitorCommand(CLI::App& app);
Action AddBenchCommand(CLI::App& app);
Action AddTopologyCommand(CLI::App& app);
Action AddInjectCommand(CLI::App& app);
Action AddSecurityCommand(CLI::App& app);
Action AddSweepCommand(CLI::App& app);

// --security DIR and --security-mode encrypt|sign on a command; `what` says what it secures.
void AddSecurityOptions(CLI::App& sub, std::string* dir, std::string* mode,
                        const std::string& what);
// With a directory: checks `identity`'s credentials and secures every participant this process
// creates afterwards; on a refused file logs the one-line reason and returns false.
bool EnableSecurity(const std::string& dir, const std::string& mode, const std::string& identity);

// Runs the plotting script on a run directory; 0 on success.
int Plot(const std::string& dir);

}  // namespace shipland::tools
