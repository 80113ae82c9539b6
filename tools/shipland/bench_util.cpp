#include "bench_util.hpp"

#include "ShiplandTypes.h"
#include "shipland/monitor/monitor.hpp"
#include "shipland/recording/reader.hpp"

#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <thread>

namespace shipland::tools {

using Clock = std::chrono::steady_clock;

std::vector<std::string> With(std::vector<std::string> argv, const std::vector<std::string>& more) {
  argv.insert(argv.end(), more.begin(), more.end());
  return argv;
}

int RunToEnd(launch::ProcessSet& procs, const std::string& name,
             const std::vector<std::string>& argv, const std::string& log, double timeout_s) {
  launch::Child& c = procs.Start(name, argv, log);
  const auto by = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (!c.exited) {
    procs.Poll();
    if (c.exited) break;
    if (Clock::now() > by) {
      spdlog::error("{} still running after {:.0f} s: stopping it (see {})", name, timeout_s, log);
      procs.Stop(c, std::chrono::milliseconds(3000));
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return c.status;
}

bool Succeeded(int status) {
  return status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

namespace {
// The scenario edited, written into dir as `name` (file paths in it made absolute).
std::string EditedScenario(const std::string& scenario, const std::filesystem::path& dir,
                           const std::string& name, const std::function<void(YAML::Node&)>& edit) {
  YAML::Node root = YAML::LoadFile(scenario);
  edit(root);
  const auto base = std::filesystem::absolute(scenario).parent_path();
  if (root["vessel"] && root["vessel"]["source"] && root["vessel"]["source"]["file"]) {
    const std::filesystem::path f = root["vessel"]["source"]["file"].as<std::string>();
    if (f.is_relative()) root["vessel"]["source"]["file"] = (base / f).string();
  }
  const auto path = dir / name;
  std::ofstream(path) << YAML::Dump(root) << "\n";
  return path.string();
}

// {p50_us, p99_us} of values in ns.
nlohmann::json Spread(std::vector<double> ns) {
  if (ns.empty()) return {{"p50_us", nullptr}, {"p99_us", nullptr}};
  std::sort(ns.begin(), ns.end());
  auto at = [&](double q) {
    return ns[static_cast<std::size_t>(q * static_cast<double>(ns.size() - 1))];
  };
  return {{"p50_us", Median(ns) * 1e-3}, {"p99_us", at(0.99) * 1e-3}};
}
}  // namespace

std::string ScenarioWithHorizon(const std::string& scenario, double horizon_s,
                                const std::filesystem::path& dir) {
  return EditedScenario(scenario, dir, "scenario.yaml",
                        [&](YAML::Node& root) { root["simulation"]["horizon_s"] = horizon_s; });
}

std::string ScenarioWithWait(const std::string& scenario, const std::string& wait,
                             const std::filesystem::path& dir) {
  return EditedScenario(scenario, dir, "scenario_wait.yaml", [&](YAML::Node& root) {
    if (wait.rfind("spin:", 0) == 0) {
      root["timing"]["step_on"] = "loop";
      root["timing"]["spin_us"] = std::stod(wait.substr(5));
    } else {
      root["timing"]["step_on"] = wait;  // loop or listener
      root["timing"]["spin_us"] = 0.0;
    }
  });
}

nlohmann::json LockstepCriticalPath(const std::string& recording) {
  const recording::RecordingReader rec(recording);
  std::map<std::int64_t, recording::Timing> command, state, estimate;
  rec.Samples<msg::ControlCommand>(&command);
  rec.Samples<msg::QuadrotorState>(&state);
  rec.Samples<msg::DisturbanceEstimate>(&estimate);
  std::vector<double> plant, controller, observer, slack, step;
  for (const auto& [n, c] : command) {
    const auto prev = command.find(n - 1), s = state.find(n), e = estimate.find(n - 1);
    if (prev == command.end() || s == state.end() || e == estimate.end()) continue;
    const double c0 = static_cast<double>(prev->second.publish_steady_ns);
    const double sn = static_cast<double>(s->second.publish_steady_ns);
    const double en = static_cast<double>(e->second.publish_steady_ns);
    plant.push_back(sn - c0);
    controller.push_back(static_cast<double>(c.publish_steady_ns) - sn);
    observer.push_back(en - c0);
    slack.push_back(sn - en);
    step.push_back(static_cast<double>(c.publish_steady_ns) - c0);
  }
  nlohmann::json wakeups = nlohmann::json::object();
  for (const auto& row : rec.ComponentStatuses()) {
    const auto it = row.figures.find("wakeups_per_step");
    if (row.state == "stopped" && it != row.figures.end()) wakeups[row.component] = it->second;
  }
  return {{"steps_measured", step.size()},
          {"wakeups_per_step", wakeups},
          {"step", Spread(step)},
          {"plant_hop", Spread(plant)},
          {"controller_hop", Spread(controller)},
          {"observer_hop_beside", Spread(observer)},
          {"estimate_ahead_of_state", Spread(slack)}};
}

// The recording's statuses as the run's figures take them (monitor/run_figures.hpp).
std::vector<monitor::RecordedStatus> Recorded(const std::vector<recording::StatusRow>& rows) {
  std::vector<monitor::RecordedStatus> out;
  for (const auto& r : rows) {
    out.push_back({r.component, r.state == monitor::ToString(monitor::State::kRunning),
                   r.publish_system_ns, r.cpu_time_s, r.offered_deadline_missed, r.inputs,
                   r.figures});
  }
  return out;
}

// (c) Realtime, with the monitor attached for the second half.
}  // namespace shipland::tools
