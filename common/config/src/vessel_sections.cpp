// The scenario's `vessel:` section: the hull, its source (model or stream), its sea, its deck
// sensor and the air side's deck estimator.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sections.hpp"
#include "shipland/core/checks.hpp"
#include "shipland/sim/landing.hpp"
#include "shipland/sim/topology.hpp"
#include "yaml_reader.hpp"

namespace shipland::config {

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
  if (m.Has("noise")) v.noise = m.OneOf("noise", {"measured", "clean"});
  if (m.Has("latency_s")) v.latency_s = m.Number("latency_s", Seconds(true));
  if (m.Has("smoothing_hz")) {
    v.smoothing_hz = m.Number("smoothing_hz", [](double x) {
      return x >= 0.05 && x <= 10.0 ? std::string() : std::string("must be within [0.05, 10] Hz");
    });
  }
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

// vessel.estimator (docs/scenario.md): on where the deck comes measured; every key optional.
void ReadEstimator(MapReader m, const sim::SimulationSettings& sim,
                   sim::DeckEstimatorSettings& out) {
  core::DeckEstimatorParams& p = out.params;
  if (m.Has("on")) out.on = m.Bool("on");
  auto opt = [&m](const char* key, double& v, const NumberCheck& check, double unit = 1.0) {
    if (!m.Has(key)) return false;
    v = m.Number(key, check) * unit;
    return true;
  };
  out.latency_given = opt("latency_s", p.latency_s, Seconds(true));
  opt("period_s", p.period_s, [](double x) {
    return x == 0.0 || (x >= 1.5 && x <= 30.0)
               ? std::string()
               : std::string("must be 0 (from the samples) or within [1.5, 30] s");
  });
  opt("damping", p.damping, [](double x) {
    return x >= 0.02 && x <= 2.0 ? std::string() : std::string("must be within [0.02, 2]");
  });
  opt("adapt_window_s", p.adapt_window_s, Positive());
  out.heave_noise_given = opt("heave_noise_m", p.heave_noise_m, Positive());
  opt("heave_rate_noise_mps", p.heave_rate_noise_mps, Positive());
  opt("heave_acc_noise_mps2", p.heave_acc_noise_mps2, Positive());
  opt("attitude_noise_deg", p.attitude_noise_rad, Positive(), kDegToRad);
  opt("attitude_rate_noise_degps", p.attitude_rate_noise_radps, Positive(), kDegToRad);
  if (m.Has("fuse_heave_rate")) p.fuse_heave_rate = m.Bool("fuse_heave_rate");
  if (m.Has("fuse_heave_acc")) p.fuse_heave_acc = m.Bool("fuse_heave_acc");
  if (m.Has("fuse_attitude_rates")) p.fuse_attitude_rates = m.Bool("fuse_attitude_rates");
  m.Finish();
  if (p.latency_s > 0.0 && !IsMultiple(p.latency_s, sim.control_dt_s)) {
    m.Fail(m.node()["latency_s"], "latency_s",
           Format(p.latency_s) +
               " is not allowed: must be a whole number of control steps "
               "(control_dt_s " +
               Format(sim.control_dt_s) + ")");
  }
}

// The rates and accelerations a CSV log has columns for are measured; the others are derived
// from its positions (core/deck_estimator.hpp fuses only what is measured). A file that cannot
// be read is left to the replay to refuse.
namespace {
void FuseWhatTheLogHas(const std::string& file, core::DeckEstimatorParams& p) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return;
  // The header is the first non-empty line, within the file's first 64 KiB.
  std::ifstream in(file, std::ios::binary);
  std::string text(std::size_t{1} << 16, '\0');
  in.read(&text[0], static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  std::string header;
  std::stringstream lines(text);
  while (std::getline(lines, header)) {
    if (header.find_first_not_of(" \t\r") != std::string::npos) break;
  }
  if (header.empty()) return;
  std::vector<std::string> cells;
  std::stringstream row(header);
  for (std::string cell; std::getline(row, cell, ',');) {
    const auto a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
    if (a != std::string::npos) cells.push_back(cell.substr(a, b - a + 1));
  }
  auto has = [&](const std::string& quantity) {
    return std::any_of(cells.begin(), cells.end(),
                       [&](const std::string& c) { return c.rfind(quantity + "_", 0) == 0; });
  };
  p.fuse_heave_rate = has("heave_rate");
  p.fuse_heave_acc = has("heave_acc");
  p.fuse_attitude_rates = has("roll_rate") && has("pitch_rate");
}
}  // namespace

// vessel.estimator's defaults for a source (docs/scenario.md): on wherever the deck comes
// measured; the source's latency; which rates and accelerations the source measures.
void EstimatorDefaults(const VesselSourceConfig& src, bool sensor_on,
                       sim::DeckEstimatorSettings& est) {
  est.on = sensor_on || src.kind == VesselSourceConfig::Kind::kRos2Topic ||
           (src.kind == VesselSourceConfig::Kind::kReplay && src.noise == "measured");
  if (src.kind != VesselSourceConfig::Kind::kSim) est.params.latency_s = src.latency_s;
  // A ROS 2 bag's odometry has no acceleration (the reader differences its rates); a CSV log
  // may leave out rates and accelerations (the reader derives them).
  const std::string ext = std::filesystem::path(src.file).extension().string();
  if (src.kind == VesselSourceConfig::Kind::kRos2Topic || ext == ".mcap") {
    est.params.fuse_heave_acc = false;
  } else if (src.kind == VesselSourceConfig::Kind::kReplay && ext != ".sqlite" && ext != ".db") {
    FuseWhatTheLogHas(src.file, est.params);
  }
}

}  // namespace shipland::config
