// The scenario's `failsafe:` and `faults:` sections, and fault schedule files.
#include <algorithm>
#include <cmath>
#include <iterator>

#include "sections.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::config {

namespace {
const char* const kFaultKinds[] = {"freeze", "kill", "drop", "delay", "corrupt", "second_writer"};
}  // namespace

void ReadFailsafe(MapReader m, sim::FailsafeSettings& f) {
  auto num = [&](MapReader& r, const char* key, double& v, const NumberCheck& check) {
    if (r.Has(key)) v = r.Number(key, check);
  };
  num(m, "deadline_periods", f.deadline_periods, [](double x) {
    return x > 0 && x <= 1e6 ? std::string() : std::string("must be > 0 and at most 1e6");
  });
  num(m, "min_deadline_s", f.min_deadline_s, Seconds(true));
  num(m, "state_max_age_s", f.state_max_age_s, Seconds(true));
  num(m, "vessel_max_age_s", f.vessel_max_age_s, Seconds(true));
  num(m, "estimate_max_age_s", f.estimate_max_age_s, Seconds(true));
  num(m, "abort_after_s", f.abort_after_s, Seconds(true));
  if (m.Has("recover_samples")) {
    const double n = m.Number("recover_samples", [](double v) {
      return v >= 1 && v <= 1e6 && v == std::floor(v) ? std::string()
                                                      : std::string("a whole number 1..1e6");
    });
    f.recover_samples = static_cast<int>(n);
  }
  num(m, "estimate_decay_s", f.estimate_decay_s, Seconds(true));
  num(m, "hold_clearance_m", f.hold_clearance_m, NonNegative());
  num(m, "abort_height_m", f.abort_height_m, NonNegative());
  num(m, "hold_gain_per_s", f.hold_gain_per_s, Positive());
  num(m, "heave_margin_m", f.heave_margin_m, NonNegative());
  num(m, "heave_window_s", f.heave_window_s, Seconds());
  num(m, "plant_command_timeout_s", f.plant_command_timeout_s, Seconds());
  if (m.Has("envelope")) {
    MapReader e = m.Map("envelope");
    sim::SampleEnvelope& v = f.envelope;
    num(e, "max_abs_position_m", v.max_abs_position_m, Positive());
    num(e, "max_abs_altitude_m", v.max_abs_altitude_m, Positive());
    num(e, "max_abs_heave_m", v.max_abs_heave_m, Positive());
    num(e, "max_abs_tilt_rad", v.max_abs_tilt_rad, Positive());
    num(e, "max_abs_deck_tilt_rad", v.max_abs_deck_tilt_rad, Positive());
    num(e, "max_abs_heading_rad", v.max_abs_heading_rad, Positive());
    num(e, "max_abs_speed_mps", v.max_abs_speed_mps, Positive());
    num(e, "max_abs_rate_radps", v.max_abs_rate_radps, Positive());
    num(e, "max_abs_accel", v.max_abs_accel, Positive());
    num(e, "max_abs_estimate", v.max_abs_estimate, Positive());
    num(e, "max_abs_U0", v.max_abs_U0, Positive());
    if (e.Has("seq_lead_steps")) {
      v.seq_lead_steps = static_cast<std::int64_t>(e.Number("seq_lead_steps", [](double x) {
        return x >= 0 && x <= 1e9 && x == std::floor(x) ? std::string()
                                                        : std::string("a whole number 0..1e9");
      }));
    }
    e.Finish();
  }
  if (m.Has("relative_envelope")) {
    MapReader e = m.Map("relative_envelope");
    sim::RelativeEnvelope& v = f.relative;
    num(e, "max_abs_altitude_m", v.max_abs_altitude_m, Positive());
    num(e, "max_abs_tilt_error_rad", v.max_abs_tilt_error_rad, Positive());
    num(e, "max_abs_heading_error_rad", v.max_abs_heading_error_rad, Positive());
    num(e, "max_abs_climb_mps", v.max_abs_climb_mps, Positive());
    num(e, "max_abs_rate_error_radps", v.max_abs_rate_error_radps, Positive());
    e.Finish();
  }
  m.Finish();
}

std::vector<FaultSpec> ReadFaults(const YAML::Node& list, const std::string& file) {
  std::vector<FaultSpec> out;
  if (!list.IsSequence()) {
    throw ConfigError(Where(file, list) + ": faults: expected a list of faults, got '" +
                      YAML::Dump(list) + "'");
  }
  // A component names its active instance (the first, where it runs no standby); "<name>#standby"
  // its standby (docs/standby.md).
  std::vector<std::string> roles = sim::topology::RoleNames();
  for (const auto& c : StandbyCapable()) roles.push_back(sim::topology::InstanceName(c, 1));
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    if (!n.IsMap()) {
      throw ConfigError(Where(file, n) + ": faults[" + std::to_string(i) +
                        "]: expected a mapping such as {kind: freeze, target: vessel_motion, "
                        "at_s: 5, duration_s: 2}");
    }
    MapReader m(n, "faults[" + std::to_string(i) + "]", file);
    FaultSpec f;
    f.where = Where(file, n);
    const std::string kind =
        m.OneOf("kind", std::vector<std::string>(std::begin(kFaultKinds), std::end(kFaultKinds)));
    for (int k = 0; k < 6; ++k) {
      if (kind == kFaultKinds[k]) f.kind = static_cast<FaultSpec::Kind>(k);
    }
    f.at_s = m.Number("at_s", Seconds(true));
    const bool on_component =
        f.kind == FaultSpec::Kind::kFreeze || f.kind == FaultSpec::Kind::kKill;
    if (f.kind != FaultSpec::Kind::kKill) f.duration_s = m.Number("duration_s", Seconds());
    if (on_component) {
      f.target = m.OneOf("target", roles);
    } else {
      const YAML::Node t = m.node()["topic"];
      const std::string topic = m.Text("topic");
      for (const auto& spec : sim::topology::Topics()) {
        if (topic == spec.name || topic == spec.type) f.topic = spec.name;
      }
      if (f.topic.empty()) {
        std::string allowed;
        for (const auto& spec : sim::topology::Topics()) {
          allowed += (allowed.empty() ? "" : ", ") + std::string(spec.type);
        }
        m.Fail(t, "topic", "'" + topic + "' is not a topic: must be one of " + allowed);
      }
    }
    if (f.kind == FaultSpec::Kind::kCorrupt) f.field = m.Text("field");
    if (f.kind == FaultSpec::Kind::kDelay) f.delay_s = m.Number("delay_s", Seconds());
    m.Finish();
    out.push_back(f);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const FaultSpec& a, const FaultSpec& b) { return a.at_s < b.at_s; });
  return out;
}

const char* ToString(FaultSpec::Kind k) {
  return kFaultKinds[static_cast<int>(k)];
}

std::optional<FaultSpec::Kind> FaultKindFromString(const std::string& name) {
  for (std::size_t k = 0; k < std::size(kFaultKinds); ++k) {
    if (name == kFaultKinds[k]) return static_cast<FaultSpec::Kind>(k);
  }
  return std::nullopt;
}

bool ActsOnSamples(FaultSpec::Kind k) {
  return k == FaultSpec::Kind::kDrop || k == FaultSpec::Kind::kDelay ||
         k == FaultSpec::Kind::kCorrupt;
}

std::string FaultSpec::Describe() const {
  std::string out = std::string(ToString(kind)) + " " + (target.empty() ? topic : target);
  if (kind == Kind::kCorrupt) out += " field " + field;
  out += " at " + Format(at_s) + " s";
  if (kind != Kind::kKill) out += " for " + Format(duration_s) + " s";
  if (kind == Kind::kDelay) out += " by " + Format(delay_s) + " s";
  return out;
}

std::vector<FaultSpec> LoadFaultsFile(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path, "fault schedule");
  if (!root.IsMap()) {
    throw ConfigError(path + ": a fault schedule is a mapping with one key, faults: (a list)");
  }
  MapReader top(root, "", path);
  if (!top.Has("faults")) {
    throw ConfigError(path + ": a fault schedule is a mapping with one key, faults: (a list)");
  }
  std::vector<FaultSpec> faults;
  try {
    faults = ReadFaults(root["faults"], path);
  } catch (const YAML::Exception& e) {
    throw FromYaml(path, e);
  }
  top.Finish();
  return faults;
}

}  // namespace shipland::config
