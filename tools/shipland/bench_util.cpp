#include "bench_util.hpp"

#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <fstream>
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

std::string ScenarioWithHorizon(const std::string& scenario, double horizon_s,
                                const std::filesystem::path& dir) {
  YAML::Node root = YAML::LoadFile(scenario);
  root["simulation"]["horizon_s"] = horizon_s;
  const auto base = std::filesystem::absolute(scenario).parent_path();
  if (root["vessel"] && root["vessel"]["source"] && root["vessel"]["source"]["file"]) {
    const std::filesystem::path f = root["vessel"]["source"]["file"].as<std::string>();
    if (f.is_relative()) root["vessel"]["source"]["file"] = (base / f).string();
  }
  const auto path = dir / "scenario.yaml";
  std::ofstream(path) << YAML::Dump(root) << "\n";
  return path.string();
}

}  // namespace shipland::tools
