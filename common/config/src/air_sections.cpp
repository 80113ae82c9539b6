// The air and the rotors: `quadrotor.rotor_lag`, `quadrotor.drag` and `disturbance.wind`.
#include "sections.hpp"

namespace shipland::config {

// quadrotor.rotor_lag (docs/scenario.md): every key optional, a typical small rotor's.
void ReadRotorLag(MapReader r, sim::RotorLagSettings& lag) {
  lag.on = true;
  const NumberCheck tau = [](double v) {
    return v >= 0.0 && v <= 1.0 ? std::string() : std::string("must be within [0, 1] s");
  };
  if (r.Has("thrust_time_constant_s")) {
    lag.params.thrust_s = r.Number("thrust_time_constant_s", tau);
  }
  if (r.Has("torque_time_constant_s")) {
    lag.params.torque_s = r.Vector<3>("torque_time_constant_s", tau);
  }
  r.Finish();
}

// quadrotor.drag (docs/scenario.md): every key optional, a 2 kg quadrotor's.
void ReadDrag(MapReader d, sim::DragSettings& drag) {
  drag.on = true;
  if (d.Has("cd_area_m2")) drag.params.cd_area_m2 = d.Vector<3>("cd_area_m2", NonNegative());
  if (d.Has("air_density_kgpm3")) {
    drag.params.air_density_kgpm3 = d.Number("air_density_kgpm3", Positive());
  }
  if (d.Has("center_of_pressure_m")) {
    drag.params.center_of_pressure_m = d.Vector<3>("center_of_pressure_m", Any());
  }
  d.Finish();
}

// disturbance.wind (docs/scenario.md): the mean wind and its turbulence.
void ReadWind(MapReader w, std::uint64_t default_seed, sim::WindSettings& out) {
  out.on = true;
  core::WindParams& p = out.params;
  p.speed_mps = w.Number("speed_mps", [](double v) {
    return v >= 0.0 && v <= 60.0 ? std::string() : std::string("must be within [0, 60] m/s");
  });
  p.from_rad = w.Number("from_deg", [](double v) {
    return v >= -360.0 && v <= 360.0 ? std::string() : std::string("must be within [-360, 360]");
  }) * kDegToRad;
  if (w.Has("height_m")) {
    p.height_m = w.Number("height_m", [](double v) {
      return v >= 1.0 && v <= 300.0 ? std::string() : std::string("must be within [1, 300] m");
    });
  }
  if (w.Has("turbulence_intensity")) {
    p.intensity = w.Number("turbulence_intensity", [](double v) {
      return v >= 0.0 && v <= 5.0 ? std::string() : std::string("must be within [0, 5]");
    });
  }
  out.seed_given = w.Has("seed");
  p.seed = out.seed_given ? w.Unsigned("seed") : default_seed + sim::WindSettings::kWindSeedOffset;
  if (w.Has("over_deck")) p.over_deck = w.Bool("over_deck");
  if (w.Has("gust")) {
    MapReader g = w.Map("gust");
    p.gust_speed_mps = g.Number("speed_mps", [](double v) {
      return v >= 0.0 && v <= 60.0 ? std::string() : std::string("must be within [0, 60] m/s");
    });
    p.gust_from_rad = g.Number("from_deg", [](double v) {
      return v >= -360.0 && v <= 360.0 ? std::string() : std::string("must be within [-360, 360]");
    }) * kDegToRad;
    p.gust_start_s = g.Number("start_s", NonNegative());
    if (g.Has("rise_s")) p.gust_rise_s = g.Number("rise_s", Positive());
    g.Finish();
  }
  w.Finish();
}

// disturbance.airwake (docs/scenario.md): the ship's wake in that wind.
void ReadAirwake(MapReader a, std::uint64_t default_seed, sim::AirwakeSettings& out) {
  out.on = true;
  core::AirwakeParams& p = out.params;
  auto opt = [&a](const char* key, double& v, const NumberCheck& check) {
    if (a.Has(key)) v = a.Number(key, check);
  };
  opt("hangar_ahead_m", out.hangar_ahead_m, Any());
  opt("hangar_height_m", p.hangar_height_m, Positive());
  opt("hangar_width_m", p.hangar_width_m, Positive());
  opt("deficit", p.deficit, [](double v) {
    return v >= 0.0 && v <= 1.0 ? std::string() : std::string("must be within [0, 1]");
  });
  opt("recovery_heights", p.recovery_heights, Positive());
  opt("downwash", p.downwash, NonNegative());
  opt("intensity", p.intensity, NonNegative());
  opt("shear_heights", p.shear_heights, Positive());
  out.seed_given = a.Has("seed");
  p.seed =
      out.seed_given ? a.Unsigned("seed") : default_seed + sim::AirwakeSettings::kAirwakeSeedOffset;
  a.Finish();
}

}  // namespace shipland::config
