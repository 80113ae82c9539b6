// The scenario's landing: `landing:` (the phases, the loop over the deck, the window) and the
// quadrotor's `gear:`.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "sections.hpp"
#include "shipland/core/checks.hpp"
#include "shipland/sim/landing.hpp"
#include "shipland/sim/topology.hpp"
#include "yaml_reader.hpp"

namespace shipland::config {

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
    if (h.Has("observer_gain_per_s")) {
      o.observer_gain_per_s = h.Number("observer_gain_per_s", NonNegative());
    }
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

}  // namespace shipland::config
