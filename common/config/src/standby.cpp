// The scenario's `standby:` section and the launch's --standby list: which components run a
// second instance (docs/standby.md).
#include <set>
#include <sstream>

#include "sections.hpp"

namespace shipland::config {

const std::vector<std::string>& StandbyCapable() {
  // Not the plant: it is the vehicle itself.
  static const std::vector<std::string> names = {"vessel_motion", "disturbance_observer",
                                                 "landing_controller"};
  return names;
}

namespace {

std::string Allowed() {
  std::string out;
  for (const auto& n : StandbyCapable()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The problem with name as the next of seen, or empty.
std::string Problem(const std::string& name, const std::set<std::string>& seen) {
  const auto& ok = StandbyCapable();
  if (std::find(ok.begin(), ok.end(), name) == ok.end()) {
    return "'" + name + "' is not allowed: a standby runs for " + Allowed() +
           (name == "quadrotor_plant" ? " (the plant is the vehicle itself)" : "");
  }
  if (seen.count(name) != 0) return "'" + name + "' is named twice";
  return "";
}

// restart: {NAME: on-failure | never, ...}
void ReadRestart(MapReader m, sim::StandbySettings& s) {
  std::set<std::string> seen;
  for (const auto& item : m.node()) {
    const std::string name = item.first.Scalar();
    const std::string problem = Problem(name, seen);
    if (!problem.empty()) m.Fail(item.first, name, problem);
    seen.insert(name);
    if (m.OneOf(name, {"on-failure", "never"}) == "on-failure") s.restart.push_back(name);
  }
  m.Finish();
}

}  // namespace

std::vector<std::string> ParseStandbyList(const std::string& text, const std::string& where) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  std::stringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) {
    const std::string problem = Problem(name, seen);
    if (!problem.empty()) throw ConfigError(where + ": " + problem);
    seen.insert(name);
    out.push_back(name);
  }
  if (out.empty())
    throw ConfigError(where + ": expected a list such as landing_controller," +
                      "disturbance_observer (of " + Allowed() + ")");
  return out;
}

void ReadStandby(MapReader m, sim::StandbySettings& s) {
  if (m.Has("components")) {
    const YAML::Node list = m.node()["components"];
    if (!list.IsSequence()) {
      m.Fail(list, "components",
             "expected a list such as [landing_controller] (of " + Allowed() + ")");
    }
    std::set<std::string> seen;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item = "components[" + std::to_string(i) + "]";
      if (!list[i].IsScalar())
        m.Fail(list[i], item, "expected a component name (of " + Allowed() + ")");
      const std::string problem = Problem(list[i].Scalar(), seen);
      if (!problem.empty()) m.Fail(list[i], item, problem);
      seen.insert(list[i].Scalar());
      s.components.push_back(list[i].Scalar());
    }
  }
  auto positive = [](double v) {
    return v > 0.0 && v <= 3600.0 ? std::string() : std::string("must be > 0 and <= 3600 s");
  };
  if (m.Has("failover_s")) s.failover_s = m.Number("failover_s", positive);
  if (m.Has("startup_grace_s")) s.startup_grace_s = m.Number("startup_grace_s", positive);
  if (m.Has("restart")) ReadRestart(m.Map("restart"), s);
  if (m.Has("state_period_s")) s.state_period_s = m.Number("state_period_s", positive);
  if (m.Has("rejoin_timeout_s")) s.rejoin_timeout_s = m.Number("rejoin_timeout_s", positive);
  m.Finish();
}

void CheckStandby(const ScenarioConfig& c, const std::string& where) {
  const sim::StandbySettings& s = c.standby;
  if (s.Has("vessel_motion") && c.timing.mode == sim::TimingMode::kRealtime) {
    // Two paced sources started apart publish the same step at different times: a reader
    // that changed over would find the stream's time jump (docs/standby.md).
    throw ConfigError(where +
                      ": a standby vessel_motion runs in lockstep only (in realtime two "
                      "paced sources started apart are not on one clock); choose "
                      "landing_controller or disturbance_observer, or timing.mode "
                      "lockstep");
  }
  for (const std::string& name : s.restart) {
    if (!s.Has(name)) {
      throw ConfigError(where + ": standby.restart: " + name +
                        " restarts as the standby of the instance that took over, so it needs "
                        "one: add it to standby.components (or --standby)");
    }
  }
  if (s.Has("vessel_motion") && c.vessel_source.kind == VesselSourceConfig::Kind::kRos2Topic) {
    throw ConfigError(where + ": a standby vessel_motion cannot read a live ros2_topic source " +
                      "(two readers of one live stream do not see the same samples)");
  }
}

}  // namespace shipland::config
