// shipland: one command with subcommands, in the style of `fastdds` or `ros2` verbs.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include <new>

#include "commands.hpp"
#include "shipland/dds/participant.hpp"
#include "shipland/dds/teardown.hpp"
#include "shipland/resources/resources.hpp"

int main(int argc, char** argv) {
  shipland::dds::InstallLastResort("shipland");
  CLI::App app{
      "shipland: land a quadrotor on a moving vessel (disturbance observer + saturated "
      "backstepping), as a distributed DDS system or a single-process simulator"};
  app.set_version_flag("--version", [] {
    namespace res = shipland::resources;
    const res::Resources& r = res::Find();
    return std::string("shipland ") + SHIPLAND_VERSION + "\nresources: " +
           (r.dir.empty() ? "none found (looked for " + res::SearchedPlaces() + ")"
                          : r.dir + " (" + r.kind + ")") +
           "\nfast dds: " + res::FastDdsRuntimeVersion() + " (built against " +
           res::FastDdsBuildVersion() + ")";
  });
  app.require_subcommand(1);
  std::string level = "info";
  app.add_option("--log-level", level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  bool ros2_names = false;
  app.add_flag("--ros2-names", ros2_names,
               "ROS 2 names on the wire for every DDS command (launch, record, monitor, inject): "
               "topic shipland/x as rt/shipland/x, type shipland::msg::T as "
               "shipland_msgs::msg::dds_::T_ (ros2/shipland_msgs), so that ROS 2 tools see the "
               "run; launch passes it to every process it starts");

  std::vector<std::pair<CLI::App*, shipland::tools::Action>> commands;
  auto add = [&](auto adder) {
    const std::size_t before = app.get_subcommands({}).size();
    auto action = adder(app);
    commands.emplace_back(app.get_subcommands({}).at(before), std::move(action));
  };
  add(shipland::tools::AddSimCommand);
  add(shipland::tools::AddSweepCommand);
  add(shipland::tools::AddPlotCommand);
  add(shipland::tools::AddLaunchCommand);
  add(shipland::tools::AddRecordCommand);
  add(shipland::tools::AddExportCommand);
  add(shipland::tools::AddCompareCommand);
  add(shipland::tools::AddMonitorCommand);
  add(shipland::tools::AddBenchCommand);
  add(shipland::tools::AddTopologyCommand);
  add(shipland::tools::AddInjectCommand);
  add(shipland::tools::AddSecurityCommand);

  // One set of exit codes for every command: 0 done, 1 the run failed, 2 bad input or usage
  // (CLI11's own codes, 105 and up, are not passed on).
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  shipland::dds::UseRos2Names(ros2_names);
  // Log lines go to stderr: stdout carries what a command outputs (tables, --json lines).
  spdlog::set_default_logger(spdlog::stderr_color_mt("shipland"));
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  // What a command's libraries throw past it is one line and exit 1, never an abort.
  try {
    for (auto& [sub, action] : commands) {
      if (sub->parsed()) return action();
    }
  } catch (const std::bad_alloc&) {
    spdlog::error("out of memory");
    return 1;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 2;
}
