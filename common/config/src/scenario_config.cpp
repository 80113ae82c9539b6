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

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// True if a is a whole multiple of b, to round-off.
bool IsMultiple(double a, double b) {
  const double r = a / b;
  return std::llround(r) >= 1 && std::abs(r - std::round(r)) < 1e-9 * std::max(1.0, r);
}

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

// quadrotor.gear: every key optional; checked against the plant step where the scenario is whole.
void ReadGear(MapReader m, sim::GearSettings& out) {
  out.on = true;
  core::GearParams& g = out.params;
  auto opt = [&m](const char* key, double& v, const NumberCheck& check) {
    if (m.Has(key)) v = m.Number(key, check);
  };
  opt("height_m", g.height_m, Positive());
  opt("half_span_m", g.half_span_m, Positive());
  opt("stiffness_N_per_m", g.stiffness_N_per_m, Positive());
  opt("damping_Ns_per_m", g.damping_Ns_per_m, Positive());
  opt("friction_Ns_per_m", g.friction_Ns_per_m, NonNegative());
  opt("friction_coefficient", g.friction_coefficient, NonNegative());
  m.Finish();
}

void ReadQuadrotor(MapReader m, core::QuadrotorParams& p, core::QuadrotorState& x0,
                   sim::GearSettings& gear) {
  if (m.Has("gear")) ReadGear(m.Map("gear"), gear);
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

// vessel.source: a relative file name is taken from the scenario file's directory.
void ReadVesselSource(MapReader m, const std::string& scenario_file, bool check_files,
                      sim::TimingMode mode, VesselSourceConfig& v) {
  const std::string kind = m.OneOf("kind", {"sim", "replay", "ros2_topic"});
  v.kind = kind == "replay"       ? VesselSourceConfig::Kind::kReplay
           : kind == "ros2_topic" ? VesselSourceConfig::Kind::kRos2Topic
                                  : VesselSourceConfig::Kind::kSim;
  if (v.kind == VesselSourceConfig::Kind::kRos2Topic) {
    const YAML::Node t = m.node()["topic"];
    if (!t || !t.IsScalar() || t.Scalar().size() < 2 || t.Scalar()[0] != '/') {
      m.Fail(t, "topic",
             "ros2_topic needs the ROS 2 topic of its nav_msgs/msg/Odometry, "
             "such as /ship/odom (a name from /)");
    }
    m.Has("topic");
    v.topic = t.Scalar();
    if (m.Has("max_age_s")) v.max_age_s = m.Number("max_age_s", Seconds());
    if (mode == sim::TimingMode::kLockstep) {
      m.Fail(m.node()["kind"], "kind",
             "ros2_topic is a live topic: it needs timing.mode realtime (a live ship has no "
             "steps to keep lockstep with)");
    }
    m.Finish();
    return;
  }
  if (v.kind == VesselSourceConfig::Kind::kReplay || m.Has("file")) {
    const YAML::Node f = m.node()["file"];
    if (!f || !f.IsScalar() || f.Scalar().empty()) {
      m.Fail(f, "file",
             "replay needs a file: a shipland recording (.sqlite), an MCAP file (.mcap) or a "
             "CSV motion log");
    }
    m.Has("file");
    std::filesystem::path path(f.Scalar());
    if (path.is_relative()) path = std::filesystem::path(scenario_file).parent_path() / path;
    if (check_files && !std::filesystem::exists(path)) {
      m.Fail(f, "file", path.string() + ": no such file");
    }
    v.file = path.string();
  }
  if (m.Has("interpolation")) v.interpolation = m.OneOf("interpolation", {"linear", "hermite"});
  if (m.Has("end")) v.end = m.OneOf("end", {"stop", "hold", "loop"});
  if (m.Has("rate")) v.rate = m.Number("rate", NonNegative());
  const NumberCheck within = [](double x) {
    return std::abs(x) <= kMaxSeconds ? std::string() : std::string("must be within +-1e9 s");
  };
  if (m.Has("start_s")) v.start_s = m.Number("start_s", within);
  if (m.Has("end_s")) v.end_s = m.Number("end_s", within);
  if (m.Has("max_gap_s")) v.max_gap_s = m.Number("max_gap_s", Seconds());
  if (m.Has("topic")) {
    const YAML::Node t = m.node()["topic"];
    if (!t.IsScalar() || t.Scalar().empty())
      m.Fail(t, "topic", "must be a topic name of the MCAP file");
    v.topic = t.Scalar();
  }
  m.Finish();
}

void ReadVessel(MapReader m, core::VesselParams& p, core::VesselState& x0) {
  MapReader inertia = m.Map("inertia");
  p.m11_kg = inertia.Number("m11_kg", Positive());
  p.m22_kg = inertia.Number("m22_kg", Positive());
  p.m33_kg = inertia.Number("m33_kg", Positive());
  p.m44_kgm2 = inertia.Number("m44_kgm2", Positive());
  inertia.Finish();
  MapReader damping = m.Map("damping");
  p.d11 = damping.Number("d11", NonNegative());
  p.d22 = damping.Number("d22", NonNegative());
  p.d33 = damping.Number("d33", NonNegative());
  p.d44 = damping.Number("d44", NonNegative());
  damping.Finish();
  MapReader inputs = m.Map("inputs");
  p.tau_x_N = inputs.Number("tau_x_N", Any());
  p.tau_y_N = inputs.Number("tau_y_N", Any());
  p.tau_z_Nm = inputs.Number("tau_z_Nm", Any());
  inputs.Finish();
  MapReader init = m.Map("initial");
  x0 = core::VesselState{};
  x0.z2_m = init.Number("heave_m", Any());
  x0.psi2_rad = init.Number("heading_rad", Any());
  const Eigen::Vector3d v = init.Vector<3>("body_velocity_mps", Any());
  x0.u2_mps = v.x();
  x0.v2_mps = v.y();
  x0.w2_mps = v.z();
  x0.r2_radps = init.Number("yaw_rate_radps", Any());
  init.Finish();
  m.Finish();
}

void ReadDisturbance(MapReader m, core::VesselDisturbanceParams& vd,
                     core::QuadrotorDisturbanceParams& qd) {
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

// vessel.waves (docs/scenario.md): the sea, the ship's speed and heading in it, and optionally
// the response operators.
void ReadWaves(MapReader m, std::uint64_t default_seed, sim::WaveVesselSettings& w) {
  w.on = true;
  core::SeaParams& p = w.sea;
  p.Hs_m = m.Number("hs_m", NonNegative());
  p.Tp_s = m.Number("tp_s", Positive());
  if (m.Has("peak_enhancement")) {
    p.gamma = m.Number("peak_enhancement", [](double v) {
      return v >= 1.0 && v <= 10.0 ? std::string() : std::string("must be within [1, 10]");
    });
  }
  p.heading_rad = m.Number("heading_deg", [](double v) {
    return v >= -360.0 && v <= 360.0 ? std::string() : std::string("must be within [-360, 360]");
  }) * kDegToRad;
  p.ship_speed_mps = m.Has("ship_speed_mps") ? m.Number("ship_speed_mps", NonNegative()) : 0.0;
  if (m.Has("components")) {
    const double n = m.Number("components", [](double v) {
      return v >= 1 && v <= 5000 && v == std::floor(v)
                 ? std::string()
                 : std::string("must be a whole number from 1 to 5000");
    });
    p.components = static_cast<int>(n);
  }
  w.seed_given = m.Has("seed");
  p.seed = w.seed_given ? m.Unsigned("seed") : default_seed;
  if (m.Has("response")) {
    MapReader r = m.Map("response");
    auto axis = [&r](const char* name, core::ResponseOperator& h) {
      if (!r.Has(name)) return;
      MapReader a = r.Map(name);
      h.wn_radps = a.Number("natural_frequency_radps", Positive());
      h.zeta = a.Number("damping_ratio", NonNegative());
      if (a.Has("gain")) h.gain = a.Number("gain", NonNegative());
      a.Finish();
    };
    axis("heave", w.response.heave);
    axis("roll", w.response.roll);
    axis("pitch", w.response.pitch);
    r.Finish();
  }
  m.Finish();
}

// vessel.sensor (docs/scenario.md): every key optional, the defaults a typical unit's. Its
// period and latency are whole numbers of control steps.
void ReadSensor(MapReader m, const sim::SimulationSettings& sim, sim::DeckSensorSettings& out) {
  out.on = true;
  core::DeckSensorParams& p = out.params;
  p.seed = sim.seed + sim::DeckSensorSettings::kSensorSeedOffset;  // not the quadrotor's noise
  auto opt = [&m](const char* key, double& v, const NumberCheck& check, double unit = 1.0) {
    if (m.Has(key)) v = m.Number(key, check) * unit;
  };
  opt("rate_hz", p.rate_hz, Positive());
  opt("latency_s", p.latency_s, Seconds(true));
  opt("heave_noise_m", p.heave_noise_m, NonNegative());
  opt("heave_noise_fraction", p.heave_noise_fraction, NonNegative());
  opt("heave_rate_noise_mps", p.heave_rate_noise_mps, NonNegative());
  opt("heave_acc_noise_mps2", p.heave_acc_noise_mps2, NonNegative());
  opt("attitude_noise_deg", p.attitude_noise_rad, NonNegative(), kDegToRad);
  opt("attitude_rate_noise_degps", p.attitude_rate_noise_radps, NonNegative(), kDegToRad);
  opt("heave_bias_m", p.heave_bias_m, Any());
  opt("roll_bias_deg", p.roll_bias_rad, Any(), kDegToRad);
  opt("pitch_bias_deg", p.pitch_bias_rad, Any(), kDegToRad);
  out.seed_given = m.Has("seed");
  if (out.seed_given) p.seed = m.Unsigned("seed");
  m.Finish();
  const YAML::Node& n = m.node();
  if (!IsMultiple(1.0 / p.rate_hz, sim.control_dt_s)) {
    m.Fail(n["rate_hz"], "rate_hz",
           Format(p.rate_hz) +
               " is not allowed: its period must be a whole number of control "
               "steps (control_dt_s " +
               Format(sim.control_dt_s) + ")");
  }
  if (p.latency_s > 0.0 && !IsMultiple(p.latency_s, sim.control_dt_s)) {
    m.Fail(n["latency_s"], "latency_s",
           Format(p.latency_s) +
               " is not allowed: must be a whole number of control steps "
               "(control_dt_s " +
               Format(sim.control_dt_s) + ")");
  }
}

// landing.window (docs/scenario.md): the deck forecast the final descent waits for, its
// predictor checked whole (DeckPredictor); ReadLanding checks the final descent it implies.
void ReadWindow(MapReader w, const sim::SimulationSettings& sim, sim::LandingWindowSettings& out) {
  out.on = true;
  auto opt = [](MapReader& m, const char* key, double& v, const NumberCheck& check) {
    if (m.Has(key)) v = m.Number(key, check);
  };
  opt(w, "margin", out.margin, [](double v) {
    return v > 0.0 && v <= 1.0 ? std::string() : std::string("must be within (0, 1]");
  });
  opt(w, "sigmas", out.sigmas, NonNegative());
  opt(w, "spread_s", out.spread_s, Seconds(true));
  opt(w, "commit_s", out.commit_s, Seconds(true));
  if (w.Has("predictor")) {
    MapReader m = w.Map("predictor");
    core::DeckPredictorParams& p = out.predictor;
    opt(m, "sample_dt_s", p.sample_dt_s, [&sim](double v) {
      return v >= sim.control_dt_s && v <= 10.0 ? std::string()
                                                : "must be within [simulation.control_dt_s " +
                                                      Format(sim.control_dt_s) + ", 10] s";
    });
    if (m.Has("order")) {
      p.order = static_cast<int>(m.Number("order", [](double v) {
        return v >= 1 && v <= 500 && v == std::floor(v) ? std::string()
                                                        : std::string(
                                                              "must be a whole number "
                                                              "from 1 to 500");
      }));
    }
    opt(m, "window_s", p.window_s, Seconds());
    opt(m, "refit_every_s", p.refit_every_s, Seconds());
    opt(m, "first_fit_s", p.first_fit_s, Seconds(true));
    m.Finish();
    try {
      core::DeckPredictor check(p);
    } catch (const core::ParameterError& e) {
      const std::string what = e.what();  // "predictor.<key>: ..."
      const std::string key = what.substr(10, what.find(':') - 10);
      const YAML::Node at = m.node()[key];
      m.Fail(at.IsDefined() ? at : m.node(), key, what.substr(what.find(':') + 2));
    }
  }
  w.Finish();
}

// landing (docs/scenario.md): the descent profile, checked whole (DescentProfile).
void ReadLanding(MapReader m, const sim::SimulationSettings& sim, sim::LandingSettings& out) {
  out.on = true;
  core::DescentParams& d = out.descent;
  auto opt = [&m](const char* key, double& v, const NumberCheck& check) {
    if (m.Has(key)) v = m.Number(key, check);
  };
  opt("hold_height_m", d.hold_height_m, Positive());
  opt("touchdown_height_m", d.touchdown_height_m, NonNegative());
  opt("descent_speed_mps", d.descent_speed_mps, Positive());
  opt("touchdown_speed_mps", d.touchdown_speed_mps, Positive());
  opt("max_accel_mps2", d.max_accel_mps2, Positive());
  opt("descent_start_s", out.descent_start_s, Seconds(true));
  opt("final_height_m", out.final_height_m, NonNegative());
  opt("retry_after_s", out.retry_after_s, Seconds(true));
  if (m.Has("point_m")) {
    const Eigen::Vector2d p = m.Vector<2>("point_m", Any());
    out.point_x_m = p.x();
    out.point_y_m = p.y();
  }
  if (m.Has("horizontal")) {
    MapReader h = m.Map("horizontal");
    sim::HorizontalSettings& o = out.horizontal;
    o.on = true;
    if (h.Has("position_gain_per_s2"))
      o.position_gain_per_s2 = h.Number("position_gain_per_s2", Positive());
    if (h.Has("velocity_gain_per_s"))
      o.velocity_gain_per_s = h.Number("velocity_gain_per_s", Positive());
    if (h.Has("max_tilt_deg")) {
      o.max_tilt_rad = h.Number("max_tilt_deg", OpenInterval(0.0, 60.0, "degrees")) * kDegToRad;
    }
    if (h.Has("filter_radps")) o.filter_radps = h.Number("filter_radps", Positive());
    if (o.filter_radps * sim.control_dt_s > 0.5) {
      const YAML::Node at = h.node()["filter_radps"];
      h.Fail(at.IsDefined() ? at : h.node(), "filter_radps",
             Format(o.filter_radps) + " rad/s is not allowed: the filter steps at " +
                 "simulation.control_dt_s = " + Format(sim.control_dt_s) +
                 " s, so it must be at most " + Format(0.5 / sim.control_dt_s));
    }
    h.Finish();
  }
  if (m.Has("limits")) {
    MapReader l = m.Map("limits");
    sim::TouchdownLimits& t = out.limits;
    auto lim = [&l](const char* key, double& v, double scale) {
      if (l.Has(key)) v = l.Number(key, Positive()) * scale;
    };
    lim("sink_speed_mps", t.sink_speed_mps, 1.0);
    lim("miss_distance_m", t.miss_distance_m, 1.0);
    lim("deck_roll_deg", t.deck_roll_rad, kDegToRad);
    lim("deck_pitch_deg", t.deck_pitch_rad, kDegToRad);
    lim("deck_heave_rate_mps", t.deck_heave_rate_mps, 1.0);
    l.Finish();
  }
  // `window: false` (for a sweep of a shipped file without it) is no window.
  if (m.Has("window") && !(m.node()["window"].IsScalar() && m.Bool("window") == false)) {
    ReadWindow(m.Map("window"), sim, out.window);
  }
  m.Finish();
  try {
    core::DescentProfile check(d);
    if (out.window.on) sim::FinalDescentParams(out);
  } catch (const core::ParameterError& e) {
    // "landing.<key>: ..." at that key, or at the section.
    const std::string what = e.what();
    const std::string key = what.substr(8, what.find(':') - 8);
    const YAML::Node at = m.node()[key];
    m.Fail(at.IsDefined() ? at : m.node(), key, what.substr(what.find(':') + 2));
  }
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
  if (top.Has("monitoring")) {
    MapReader m = top.Map("monitoring");
    if (m.Has("metrics_port")) {
      const double port = m.Number("metrics_port", [](double v) {
        return v >= 0 && v <= 65535 && v == static_cast<int>(v)
                   ? std::string()
                   : std::string("must be a whole number from 0 to 65535");
      });
      out.monitoring.metrics_port = static_cast<int>(port);
    }
    if (m.Has("metrics_bind")) {
      const YAML::Node b = m.node()["metrics_bind"];
      if (!b.IsScalar() || b.Scalar().empty())
        m.Fail(b, "metrics_bind", "expected an address such as 127.0.0.1");
      out.monitoring.metrics_bind = b.Scalar();
    }
    m.Finish();
  }
  ReadQuadrotor(top.Map("quadrotor"), s.quadrotor, s.quadrotor_initial, s.gear);
  if (s.gear.on) {
    try {
      core::GearContact check(s.gear.params, s.quadrotor, s.sim.plant_dt_s);
    } catch (const core::ParameterError& e) {
      const std::string what = e.what();
      throw ConfigError(Where(source, root["quadrotor"]["gear"]) +
                        ": quadrotor.gear: " + what.substr(what.find(':') + 2));
    }
  }
  {
    MapReader vessel = top.Map("vessel");
    if (vessel.Has("source")) {
      ReadVesselSource(vessel.Map("source"), source, check_files, out.timing.mode,
                       out.vessel_source);
    }
    if (vessel.Has("waves")) {
      if (out.vessel_source.kind != VesselSourceConfig::Kind::kSim) {
        vessel.Fail(vessel.node()["waves"], "waves",
                    "is not allowed with vessel.source kind replay or ros2_topic: the deck's "
                    "motion is the stream's (remove one of them)");
      }
      ReadWaves(vessel.Map("waves"), s.sim.seed, s.waves);
    }
    if (vessel.Has("sensor")) {
      if (out.vessel_source.kind != VesselSourceConfig::Kind::kSim) {
        vessel.Fail(vessel.node()["sensor"], "sensor",
                    "is not allowed with vessel.source kind replay or ros2_topic: a recorded or "
                    "live stream is what a ship measured already (remove one of them)");
      }
      ReadSensor(vessel.Map("sensor"), s.sim, s.sensor);
    }
    ReadVessel(vessel, s.vessel, s.vessel_initial);
  }
  ReadDisturbance(top.Map("disturbance"), s.vessel_disturbance, s.quadrotor_disturbance);
  ReadController(top.Map("controller"), s.controller, s.reference, s.anti_windup);
  if (top.Has("landing")) ReadLanding(top.Map("landing"), s.sim, s.landing);
  if (top.Has("failsafe")) ReadFailsafe(top.Map("failsafe"), s.failsafe);
  if (top.Has("faults")) out.faults = ReadFaults(root["faults"], source);
  if (top.Has("realtime")) ReadRealtime(top.Map("realtime"), out.realtime);
  if (top.Has("standby")) ReadStandby(top.Map("standby"), s.standby);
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

std::string Format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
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
