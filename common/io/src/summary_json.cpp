#include "shipland/io/summary_json.hpp"

#include <fmt/format.h>

#include <fstream>
#include <stdexcept>

namespace shipland::io {

namespace {
nlohmann::json Array4(const core::Vec4& v) {
  return {v[0], v[1], v[2], v[3]};
}
}  // namespace

nlohmann::json LandingToJson(const sim::Scenario& scenario,
                             const std::optional<sim::TouchdownSample>& t,
                             const sim::Summary& summary) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  const sim::TouchdownLimits& l = scenario.landing.limits;
  nlohmann::json j;
  j["limits"] = {{"sink_speed_mps", l.sink_speed_mps},
                 {"miss_distance_m", l.miss_distance_m},
                 {"deck_roll_deg", l.deck_roll_rad * kDeg},
                 {"deck_pitch_deg", l.deck_pitch_rad * kDeg},
                 {"deck_heave_rate_mps", l.deck_heave_rate_mps}};
  j["landed"] = t.has_value() && t->within_limits();
  j["descents"] = summary.descents;
  j["wave_offs"] = summary.wave_offs;
  if (!t) {
    j["touchdown"] = nullptr;
    j["failure"] = scenario.gear.on ? "no touchdown" : "no gear (quadrotor.gear)";
    return j;
  }
  j["touchdown"] = {{"step", t->k},
                    {"t_s", t->t_s},
                    {"sink_speed_mps", t->sink_speed_mps},
                    {"miss_distance_m", t->miss_distance_m},
                    {"deck_roll_deg", t->deck_roll_rad * kDeg},
                    {"deck_pitch_deg", t->deck_pitch_rad * kDeg},
                    {"deck_heave_rate_mps", t->deck_heave_rate_mps},
                    {"roll_deg", t->roll_rad * kDeg},
                    {"pitch_deg", t->pitch_rad * kDeg},
                    {"within_limits", t->within_limits()}};
  j["failure"] = t->within_limits() ? nlohmann::json(nullptr) : nlohmann::json(t->outside);
  return j;
}

std::string LandingLine(const nlohmann::json& j) {
  const std::int64_t waveoffs = j.value("wave_offs", std::int64_t{0});
  const std::string tail = fmt::format("; {} wave-off{}", waveoffs, waveoffs == 1 ? "" : "s");
  if (j["touchdown"].is_null()) {
    return fmt::format("not landed: {}{}", j["failure"].get<std::string>(), tail);
  }
  const auto& t = j["touchdown"];
  const auto& l = j["limits"];
  const std::string how = fmt::format(
      "at t = {:.3f} s: sink {:.3f} m/s (limit {}), {:.3f} m from the landing point ({}), deck "
      "roll {:.2f} deg ({}), pitch {:.2f} deg ({}), heave rate {:.2f} m/s ({})",
      t["t_s"].get<double>(), t["sink_speed_mps"].get<double>(), l["sink_speed_mps"].get<double>(),
      t["miss_distance_m"].get<double>(), l["miss_distance_m"].get<double>(),
      t["deck_roll_deg"].get<double>(), l["deck_roll_deg"].get<double>(),
      t["deck_pitch_deg"].get<double>(), l["deck_pitch_deg"].get<double>(),
      t["deck_heave_rate_mps"].get<double>(), l["deck_heave_rate_mps"].get<double>());
  if (j["landed"].get<bool>()) return "landed " + how + tail;
  return "not landed: touched down outside landing.limits (" + j["failure"].get<std::string>() +
         ") " + how + tail;
}

nlohmann::json SummaryToJson(const sim::Summary& s, const sim::SummaryOptions& o,
                             const sim::Scenario& scenario, const RunInfo& info) {
  nlohmann::json j;
  j["scenario"] = info.scenario_file;
  j["mode"] = info.mode;
  j["seed"] = scenario.sim.seed;
  j["horizon_s"] = o.horizon_s;
  j["control_dt_s"] = scenario.sim.control_dt_s;
  j["steps"] = s.steps;
  j["finite"] = s.finite;
  j["first_non_finite"] =
      s.first_non_finite_step
          ? nlohmann::json{{"step", *s.first_non_finite_step}, {"t_s", s.first_non_finite_t_s}}
          : nlohmann::json(nullptr);
  static const char* kE1[4] = {"z_e", "phi_e", "theta_e", "psi_e"};
  nlohmann::json e1;
  for (int i = 0; i < 4; ++i) {
    e1[kE1[i]] = {{"final", s.e1_final[i]},
                  {"rms_last_window", s.e1_rms_window[i]},
                  {"max_abs", s.e1_max_abs[i]}};
  }
  j["e1"] = e1;
  j["rms_window_s"] = o.rms_window_s;
  j["settle_band_m"] = o.settle_band_m;
  j["z_settle_time_s"] =
      s.z_settle_time_s ? nlohmann::json(*s.z_settle_time_s) : nlohmann::json(nullptr);
  j["saturated_fraction"] = s.saturated_fraction;
  j["saturated_fraction_per_input"] = s.saturated_fraction_per_input;
  j["observer_transient_s"] = o.observer_transient_s;
  j["observer_error_max_after_transient"] = Array4(s.observer_error_max_after_transient);
  j["bounds"] = {{"lower", Array4(scenario.controller.bounds.lower)},
                 {"upper", Array4(scenario.controller.bounds.upper)}};
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  if (const auto& f = s.forecast_error) {
    j["deck_forecast_error"] = {{"forecasts", f->count},
                                {"horizon_s", f->horizon_s},
                                {"heave_rms_m", f->heave_rms_m},
                                {"heave_rate_rms_mps", f->heave_rate_rms_mps},
                                {"deck_roll_rms_deg", f->roll_rms_rad * kDeg},
                                {"deck_pitch_rms_deg", f->pitch_rms_rad * kDeg}};
  } else {
    j["deck_forecast_error"] = nullptr;
  }
  if (const auto& e = s.estimate_error) {
    // Heave, heave rate and acceleration in SI, roll and pitch and their rates in degrees.
    const char* names[7] = {
        "heave_m",        "heave_rate_mps",       "heave_acc_mps2",       "deck_roll_deg",
        "deck_pitch_deg", "deck_roll_rate_degps", "deck_pitch_rate_degps"};
    nlohmann::json rms, received, nees;
    for (int i = 0; i < 7; ++i) {
      const double unit = i >= core::kRoll ? kDeg : 1.0;
      rms[names[i]] = e->rms[i] * unit;
      received[names[i]] = e->received_rms[i] * unit;
      nees[names[i]] = e->nees[i];
    }
    j["deck_estimate_error"] = {
        {"steps", e->count}, {"rms", rms}, {"received_rms", received}, {"mean_nees", nees}};
  } else {
    j["deck_estimate_error"] = nullptr;
  }
  {
    // D's channels in the units of (12), the horizontal loop's in m/s^2.
    const char* names[6] = {"D_1_mps2",   "D_2_radps2",        "D_3_radps2",
                            "D_4_radps2", "horizontal_x_mps2", "horizontal_y_mps2"};
    const sim::Summary::DisturbanceError& e = s.disturbance_error;
    nlohmann::json rms, truth;
    for (int i = 0; i < 6; ++i) {
      rms[names[i]] = e.rms[i];
      truth[names[i]] = e.true_rms[i];
    }
    j["disturbance_error"] = {{"steps", e.count}, {"rms", rms}, {"true_rms", truth}};
  }
  j["wall_time_s"] = info.wall_time_s;
  j["real_time_factor"] = info.wall_time_s > 0 ? o.horizon_s / info.wall_time_s : 0.0;
  return j;
}

void WriteJsonFile(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot create");
  out << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  if (!out) throw std::runtime_error(path + ": write failed");
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
}

}  // namespace shipland::io
