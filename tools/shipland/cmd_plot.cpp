// `shipland plot`: the figures of a run, by the plotting script under tools/plot/.
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "commands.hpp"
#include "shipland/resources/resources.hpp"

namespace shipland::tools {

namespace {

struct PlotOptions {
  std::string dir;
  std::string python = "/usr/bin/python3";  // Debian's, which sees python3-matplotlib
  std::string script;
};

std::string DefaultScript() {
  if (const char* env = std::getenv("SHIPLAND_PLOT_SCRIPT")) return env;
  return resources::Find().plot_script;
}

int RunPlot(const PlotOptions& o) {
  const std::filesystem::path dir(o.dir);
  if (!std::filesystem::exists(dir / "trajectory.csv") &&
      !std::filesystem::exists(dir / "sweep.csv")) {
    spdlog::error(
        "{}: no trajectory.csv or sweep.csv here (run `shipland sim`, `shipland launch` or "
        "`shipland sweep` first)",
        o.dir);
    return 2;
  }
  const std::string script = o.script.empty() ? DefaultScript() : o.script;
  if (script.empty()) {
    spdlog::error(
        "no plotting script found: looked beside {} (installed) and in the source tree "
        "(set --script or SHIPLAND_PLOT_SCRIPT)",
        resources::ExecutablePath());
    return 2;
  }
  if (!std::filesystem::exists(script)) {
    spdlog::error("{}: plotting script not found (set --script or SHIPLAND_PLOT_SCRIPT)", script);
    return 2;
  }
  const pid_t pid = fork();
  if (pid < 0) {
    spdlog::error("cannot start {}: fork failed", o.python);
    return 1;
  }
  if (pid == 0) {
    execl(o.python.c_str(), o.python.c_str(), script.c_str(), o.dir.c_str(),
          static_cast<char*>(nullptr));
    std::perror(("shipland plot: cannot run " + o.python).c_str());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    spdlog::error("plotting failed (exit status {}); is python3-matplotlib installed?",
                  WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    return 1;
  }
  return 0;
}

}  // namespace

int Plot(const std::string& dir) {
  PlotOptions o;
  o.dir = dir;
  return RunPlot(o);
}

Action AddPlotCommand(CLI::App& app) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* sub = app.add_subcommand(
      "plot",
      "Write the PNG figures of a run (the paper's Figs. 2-5) or of a sweep into its directory");
  sub->add_option("dir", o->dir,
                  "run directory holding trajectory.csv and summary.json, or a sweep's sweep.csv")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--python", o->python, "Python interpreter with matplotlib")
      ->capture_default_str();
  sub->add_option("--script", o->script, "plotting script (default: the project's)");
  return [o] { return RunPlot(*o); };
}

}  // namespace shipland::tools
