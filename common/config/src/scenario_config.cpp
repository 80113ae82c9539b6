#include "shipland/config/scenario_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sections.hpp"
#include "shipland/core/checks.hpp"
#include "shipland/sim/landing.hpp"
#include "shipland/sim/topology.hpp"
#include "yaml_reader.hpp"

namespace shipland::config {

namespace {

void ReadSimulation(MapReader m, sim::SimulationSettings& s) {
  s.horizon_s = m.Number("horizon_s", Seconds());
  s.plant_dt_s = m.Number("plant_dt_s", Seconds());
  s.control_dt_s = m.Number("control_dt_s", Seconds());
  s.noise_dt_s = m.Number("noise_dt_s", Seconds());
  s.seed = m.Unsigned("seed");
  m.Finish();
  const YAML::Node& n = m.node();
  // Sizes first (a ratio past what an integer holds makes the multiples meaningless).
  const double steps = s.horizon_s / s.control_dt_s;
  if (!(steps <= static_cast<double>(sim::kMaxControlSteps))) {
    m.Fail(n["horizon_s"], "horizon_s",
           Format(s.horizon_s) + " is not allowed: horizon_s / control_dt_s is " + Format(steps) +
               " steps, at most " + std::to_string(sim::kMaxControlSteps) +
               " are allowed (a run keeps one row per step and topic: 10^7 is 2.8 h at 1 kHz)");
  }
  const double substeps = s.control_dt_s / s.plant_dt_s;
  if (!(substeps <= static_cast<double>(sim::kMaxPlantSubsteps))) {
    m.Fail(n["plant_dt_s"], "plant_dt_s",
           Format(s.plant_dt_s) + " is not allowed: control_dt_s / plant_dt_s is " +
               Format(substeps) + ", at most " + std::to_string(sim::kMaxPlantSubsteps) +
               " plant steps per control step are allowed");
  }
  if (!(s.noise_dt_s / s.plant_dt_s <= static_cast<double>(sim::kMaxControlSteps))) {
    m.Fail(n["noise_dt_s"], "noise_dt_s",
           Format(s.noise_dt_s) + " is not allowed: at most " +
               std::to_string(sim::kMaxControlSteps) + " plant steps per noise step");
  }
  if (!IsMultiple(s.control_dt_s, s.plant_dt_s)) {
    m.Fail(n["control_dt_s"], "control_dt_s",
           Format(s.control_dt_s) + " is not allowed: must be a whole multiple of plant_dt_s (" +
               Format(s.plant_dt_s) + ")");
  }
  if (!IsMultiple(s.noise_dt_s, s.plant_dt_s)) {
    m.Fail(n["noise_dt_s"], "noise_dt_s",
           Format(s.noise_dt_s) + " is not allowed: must be a whole multiple of plant_dt_s (" +
               Format(s.plant_dt_s) + ")");
  }
  if (!IsMultiple(s.horizon_s, s.control_dt_s)) {
    m.Fail(n["horizon_s"], "horizon_s",
           Format(s.horizon_s) + " is not allowed: must be a whole multiple of control_dt_s (" +
               Format(s.control_dt_s) + ")");
  }
}

void ReadTiming(MapReader m, sim::Scenario& s, TimingConfig& t) {
  t.mode = ParseTimingMode(m.OneOf("mode", {"lockstep", "realtime"}));
  if (m.Has("status_rate_hz")) {
    // A period of whole control steps, so that each status falls on a step.
    const double control_hz = 1.0 / s.sim.control_dt_s;
    s.status_rate_hz = m.Number("status_rate_hz", [&](double v) {
      if (!(v > 0.0) || v > control_hz * (1.0 + 1e-12)) {
        return "must be above 0 and at most the control rate (" + Format(control_hz) + " Hz)";
      }
      return IsMultiple(1.0 / v, s.sim.control_dt_s)
                 ? std::string()
                 : "must give a period of whole control steps (control_dt_s " +
                       Format(s.sim.control_dt_s) + ")";
    });
    if (t.mode == sim::TimingMode::kLockstep) {
      m.Fail(m.node()["status_rate_hz"], "status_rate_hz",
             "is for timing.mode realtime: a lockstep run publishes a LandingStatus with every "
             "command (its trajectory pairs each step through it)");
    }
  }
  if (m.Has("startup_timeout_s")) t.startup_timeout_s = m.Number("startup_timeout_s", Seconds());
  if (m.Has("spin_us")) {
    t.spin_us = m.Number("spin_us", [](double v) {
      return v >= 0 && v <= 10000 ? std::string() : std::string("must be from 0 to 10000 us");
    });
  }
  if (m.Has("step_on")) {
    t.step_on = m.OneOf("step_on", {"loop", "listener"}) == "listener"
                    ? TimingConfig::StepOn::kListener
                    : TimingConfig::StepOn::kLoop;
  }
  if (m.Has("lockstep_max_rate_hz")) {
    t.lockstep_max_rate_hz = m.Number("lockstep_max_rate_hz", [](double v) {
      return v >= 0 && v <= 1e6 ? std::string()
                                : std::string("must be from 0 (unpaced) to 1000000 steps/s");
    });
  }
  m.Finish();
}

void ReadQuadrotor(MapReader m, core::QuadrotorParams& p, core::QuadrotorState& x0,
                   sim::GearSettings& gear, sim::RotorLagSettings& lag, sim::DragSettings& drag) {
  if (m.Has("gear")) ReadGear(m.Map("gear"), gear);
  if (m.Has("rotor_lag")) ReadRotorLag(m.Map("rotor_lag"), lag);
  if (m.Has("drag")) ReadDrag(m.Map("drag"), drag);
  p.mass_kg = m.Number("mass_kg", Positive());
  p.inertia_kgm2 = m.Vector<3>("inertia_kgm2", Positive());
  p.Kt_Ns_per_m = m.Vector<3>("translational_friction_Ns_per_m", NonNegative());
  p.Kr_Nms_per_rad = m.Vector<3>("rotational_friction_Nms_per_rad", NonNegative());
  p.gravity_mps2 = m.Number("gravity_mps2", Positive());
  MapReader init = m.Map("initial");
  x0 = core::QuadrotorState{};
  x0.p_E_m.z() = init.Number("altitude_m", Any());
  Eigen::Vector3d att = init.Vector<3>("attitude_deg", Any());
  const YAML::Node pitch = init.node()["attitude_deg"][1];
  const std::string bad_tilt = OpenInterval(-90.0, 90.0, "degrees (Assumption 2)")(att.y());
  if (!bad_tilt.empty())
    init.Fail(pitch, "attitude_deg[1]", pitch.Scalar() + " is not allowed: pitch " + bad_tilt);
  const std::string bad_roll = OpenInterval(-90.0, 90.0, "degrees (n(eta1) > 0)")(att.x());
  if (!bad_roll.empty()) {
    const YAML::Node roll = init.node()["attitude_deg"][0];
    init.Fail(roll, "attitude_deg[0]", roll.Scalar() + " is not allowed: roll " + bad_roll);
  }
  x0.eta_rad = att * kDegToRad;
  x0.V_B_mps = init.Vector<3>("body_velocity_mps", Any());
  x0.Omega_B_radps = init.Vector<3>("body_rate_degps", Any()) * kDegToRad;
  init.Finish();
  m.Finish();
}

void ReadDisturbance(MapReader m, core::VesselDisturbanceParams& vd,
                     core::QuadrotorDisturbanceParams& qd, std::uint64_t seed,
                     sim::WindSettings& wind, sim::AirwakeSettings& airwake) {
  if (m.Has("wind")) ReadWind(m.Map("wind"), seed, wind);
  if (m.Has("airwake")) {
    if (!wind.on)
      m.Fail(m.node()["airwake"], "airwake", "needs disturbance.wind: the wake is of a wind");
    ReadAirwake(m.Map("airwake"), seed, airwake);
  }
  MapReader v = m.Map("vessel");
  vd.alpha = v.Vector<3>("alpha", Any());
  vd.beta = v.Vector<3>("beta", Positive());
  vd.heave_amplitude_N = v.Number("heave_amplitude_N", Any());
  vd.heave_frequency_radps = v.Number("heave_frequency_radps", NonNegative());
  v.Finish();
  MapReader q = m.Map("quadrotor");
  qd.force_bias_N = q.Vector<3>("force_bias_N", Any());
  qd.force_sin_N = q.Vector<3>("force_sin_N", Any());
  qd.force_cos_N = q.Vector<3>("force_cos_N", Any());
  qd.omega0_radps = q.Number("omega0_radps", NonNegative());
  qd.torque_linear = q.Vector<3>("torque_linear_Nms_per_rad", Any());
  qd.torque_quadratic = q.Vector<3>("torque_quadratic_Nms2_per_rad2", Any());
  qd.noise_variance = q.Number("noise_variance", NonNegative());
  q.Finish();
  m.Finish();
}

void ReadController(MapReader m, core::ControllerParams& c, core::Reference& ref,
                    bool& anti_windup) {
  c.k1 = m.Vector<4>("k1", Positive());  // docs/modelling.md M6: "> 0"
  c.k2 = m.Vector<4>("k2", Positive());
  ref = core::Reference{};
  ref.e1d = m.Vector<4>("e1d", Any());
  MapReader sat = m.Map("saturation");
  c.bounds.lower = sat.Vector<4>("lower", Any());
  c.bounds.upper = sat.Vector<4>("upper", Any());
  for (int i = 0; i < 4; ++i) {
    if (c.bounds.lower[i] > c.bounds.upper[i]) {
      const std::string item = "lower[" + std::to_string(i) + "]";
      sat.Fail(sat.node()["lower"][i], item,
               Format(c.bounds.lower[i]) + " is not allowed: must be <= upper[" +
                   std::to_string(i) + "] (" + Format(c.bounds.upper[i]) + ")");
    }
  }
  sat.Finish();
  anti_windup = m.Has("anti_windup") && m.Bool("anti_windup");
  m.Finish();
}

// monitoring: the Prometheus endpoint.
void ReadMonitoring(MapReader m, MonitoringConfig& mon) {
  if (m.Has("metrics_port")) {
    const double port = m.Number("metrics_port", [](double v) {
      return v >= 0 && v <= 65535 && v == static_cast<int>(v)
                 ? std::string()
                 : std::string("must be a whole number from 0 to 65535");
    });
    mon.metrics_port = static_cast<int>(port);
  }
  if (m.Has("metrics_bind")) {
    const YAML::Node b = m.node()["metrics_bind"];
    if (!b.IsScalar() || b.Scalar().empty())
      m.Fail(b, "metrics_bind", "expected an address such as 127.0.0.1");
    mon.metrics_bind = b.Scalar();
  }
  m.Finish();
}

// vessel: its source (a stream excludes the simulated sea and sensor), waves, sensor, model.
void ReadVesselSection(MapReader vessel, const std::string& source, bool check_files,
                       ScenarioConfig& out) {
  if (vessel.Has("source")) {
    ReadVesselSource(vessel.Map("source"), source, check_files, out.timing.mode, out.vessel_source);
  }
  if (vessel.Has("waves")) {
    if (out.vessel_source.kind != VesselSourceConfig::Kind::kSim) {
      vessel.Fail(vessel.node()["waves"], "waves",
                  "is not allowed with vessel.source kind replay or ros2_topic: the deck's "
                  "motion is the stream's (remove one of them)");
    }
    ReadWaves(vessel.Map("waves"), out.scenario.sim.seed, out.scenario.waves);
  }
  if (vessel.Has("sensor")) {
    if (out.vessel_source.kind != VesselSourceConfig::Kind::kSim) {
      vessel.Fail(vessel.node()["sensor"], "sensor",
                  "is not allowed with vessel.source kind replay or ros2_topic: a recorded or "
                  "live stream is what a ship measured already (remove one of them)");
    }
    ReadSensor(vessel.Map("sensor"), out.scenario.sim, out.scenario.sensor);
  }
  EstimatorDefaults(out.vessel_source, out.scenario.sensor.on, out.scenario.estimator);
  if (vessel.Has("estimator")) {
    ReadEstimator(vessel.Map("estimator"), out.scenario.sim, out.scenario.estimator);
  }
  ReadVessel(vessel, out.scenario.vessel, out.scenario.vessel_initial);
}

// check_files: referenced files must exist (not so for a scenario read back from a recording).
ScenarioConfig Parse(const YAML::Node& root, const std::string& source, bool check_files) {
  ScenarioConfig out;
  out.source = source;
  if (!root.IsDefined() || root.IsNull()) throw ConfigError(source + ": the file is empty");
  MapReader top(root, "", source);
  sim::Scenario& s = out.scenario;
  ReadSimulation(top.Map("simulation"), s.sim);
  if (top.Has("timing")) ReadTiming(top.Map("timing"), s, out.timing);
  if (top.Has("monitoring")) ReadMonitoring(top.Map("monitoring"), out.monitoring);
  ReadQuadrotor(top.Map("quadrotor"), s.quadrotor, s.quadrotor_initial, s.gear, s.rotor_lag,
                s.drag);
  if (s.gear.on) {
    try {
      core::GearContact check(s.gear.params, s.quadrotor, s.sim.plant_dt_s);
    } catch (const core::ParameterError& e) {
      const std::string what = e.what();
      throw ConfigError(Where(source, root["quadrotor"]["gear"]) +
                        ": quadrotor.gear: " + what.substr(what.find(':') + 2));
    }
  }
  ReadVesselSection(top.Map("vessel"), source, check_files, out);
  ReadDisturbance(top.Map("disturbance"), s.vessel_disturbance, s.quadrotor_disturbance, s.sim.seed,
                  s.wind, s.airwake);
  ReadController(top.Map("controller"), s.controller, s.reference, s.anti_windup);
  if (top.Has("landing")) ReadLanding(top.Map("landing"), s.sim, s.landing);
  if (top.Has("failsafe")) ReadFailsafe(top.Map("failsafe"), s.failsafe);
  if (top.Has("faults")) out.faults = ReadFaults(root["faults"], source);
  if (top.Has("realtime")) ReadRealtime(top.Map("realtime"), out.realtime);
  if (top.Has("standby")) ReadStandby(top.Map("standby"), out.standby);
  MapReader obs = top.Map("observer");
  s.observer.L = obs.Vector<4>("L", Positive());
  obs.Finish();
  top.Finish();

  // Theorem 1 asks lambda_min(L) >= 1/2; the paper's own Section IV uses 0.3 (docs/modelling.md
  // M6).
  const double lmin = s.observer.L.minCoeff();
  if (lmin < 0.5) {
    out.warnings.push_back(Where(source, root["observer"]["L"]) +
                           ": observer.L: lambda_min(L) = " + Format(lmin) +
                           " is below the 1/2 that Theorem 1 asks for; the bound (32) is not "
                           "guaranteed (the paper's Section IV runs with 0.3)");
  }
  return out;
}

}  // namespace

bool IsMultiple(double a, double b) {
  const double r = a / b;
  return std::llround(r) >= 1 && std::abs(r - std::round(r)) < 1e-9 * std::max(1.0, r);
}

std::string Format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void ApplyOverrides(ScenarioConfig& c, const Overrides& o) {
  if (!o.mode.empty()) {
    try {
      c.timing.mode = ParseTimingMode(o.mode);
    } catch (const ConfigError& e) {
      throw ConfigError(std::string("--mode: ") + e.what());
    }
  }
  if (o.startup_timeout_s > 0.0) c.timing.startup_timeout_s = o.startup_timeout_s;
  if (!o.standby.empty()) c.standby.components = ParseStandbyList(o.standby, "--standby");
  if (!o.restart.empty()) c.standby.restart = ParseStandbyList(o.restart, "--restart");
}

ScenarioConfig LoadScenarioFile(const std::string& path, const Overrides& o) {
  ScenarioConfig c = LoadScenarioFile(path);
  ApplyOverrides(c, o);
  return c;
}

TimingMode ParseTimingMode(const std::string& text) {
  if (const auto m = sim::TimingModeFromString(text)) return *m;
  throw ConfigError("timing mode '" + text + "' is not allowed: must be one of lockstep, realtime");
}

std::string ScenarioDigest(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64
  for (const unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

ScenarioConfig LoadScenarioFile(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path, "scenario file");
  ScenarioConfig c;
  try {
    c = Parse(root, path, true);
  } catch (const YAML::Exception& e) {
    throw FromYaml(path, e);
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  c.digest = ScenarioDigest(text.str());
  return c;
}

ScenarioConfig LoadScenarioText(const std::string& yaml, const std::string& source) {
  const YAML::Node root = LoadYamlText(yaml, source);
  ScenarioConfig c;
  try {
    c = Parse(root, source, false);
  } catch (const YAML::Exception& e) {
    throw FromYaml(source, e);
  }
  c.digest = ScenarioDigest(yaml);
  return c;
}

}  // namespace shipland::config
