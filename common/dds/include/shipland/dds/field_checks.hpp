// The field rules of every per-step sample type: each field finite and inside the physical
// envelope of its type (scenario key failsafe.envelope), the stamp's time that of its step. A
// problem names the field, its value and what is allowed (dds/validation.hpp: the whole gate).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "ShiplandTypes.h"
#include "shipland/dds/endpoints_common.hpp"
#include "shipland/sim/scenario.hpp"

namespace shipland::dds {

// What the field rules need of a scenario.
struct ValidationLimits {
  sim::SampleEnvelope envelope;
  core::SaturationBounds bounds;
  double control_dt_s = 0.001;
  std::int64_t steps = 0;  // the horizon's last step
  static ValidationLimits Of(const sim::Scenario& s) {
    return ValidationLimits{s.failsafe.envelope, s.controller.bounds, s.sim.control_dt_s,
                            s.ControlSteps()};
  }
};

// A field's problem: its reason and "z2_m = nan" or "z2_m = 1e+308 (|z2_m| <= 30)".
struct FieldProblem {
  Refusal reason;
  std::string field;
};

namespace detail {

class FieldCheck {
 public:
  // |v| <= limit and finite.
  FieldCheck& Abs(const char* name, double v, double limit) {
    if (problem_) return *this;
    if (!std::isfinite(v)) {
      Fail(Refusal::kNotFinite, name, v, "");
    } else if (std::abs(v) > limit) {
      char lim[64];
      std::snprintf(lim, sizeof(lim), " (|%s| <= %g)", name, limit);
      Fail(Refusal::kOutOfEnvelope, name, v, lim);
    }
    return *this;
  }
  template <typename Array>
  FieldCheck& AbsAll(const char* name, const Array& a, double limit) {
    // The element's name is only spelled out for a refusal: a good sample allocates nothing.
    for (std::size_t i = 0; i < a.size() && !problem_; ++i) {
      if (std::isfinite(a[i]) && std::abs(a[i]) <= limit) continue;
      Abs((std::string(name) + "[" + std::to_string(i) + "]").c_str(), a[i], limit);
    }
    return *this;
  }
  // lo <= v <= hi and finite.
  FieldCheck& Within(const char* name, double v, double lo, double hi) {
    if (problem_) return *this;
    if (!std::isfinite(v)) {
      Fail(Refusal::kNotFinite, name, v, "");
    } else if (v < lo || v > hi) {
      char lim[96];
      std::snprintf(lim, sizeof(lim), " (%g <= %s <= %g)", lo, name, hi);
      Fail(Refusal::kOutOfEnvelope, name, v, lim);
    }
    return *this;
  }
  std::optional<FieldProblem> problem() const { return problem_; }

 private:
  void Fail(Refusal r, const std::string& name, double v, const char* limit) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), " = %g", v);
    problem_ = FieldProblem{r, name + buf + limit};
  }
  std::optional<FieldProblem> problem_;
};

inline void CheckStamp(FieldCheck& c, const msg::StepStamp& st, const ValidationLimits& l) {
  c.Within("stamp.sim_time_s", st.sim_time_s(), 0.0,
           static_cast<double>(l.steps + l.envelope.seq_lead_steps + 1) * l.control_dt_s);
}

}  // namespace detail

// The field rules of each sample type.
inline std::optional<FieldProblem> CheckFields(const msg::VesselState& m,
                                               const ValidationLimits& l) {
  const sim::SampleEnvelope& e = l.envelope;
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.Abs("x2_m", m.x2_m(), e.max_abs_position_m)
      .Abs("y2_m", m.y2_m(), e.max_abs_position_m)
      .Abs("z2_m", m.z2_m(), e.max_abs_heave_m)
      .Abs("psi2_rad", m.psi2_rad(), e.max_abs_heading_rad)
      .Abs("u2_mps", m.u2_mps(), e.max_abs_speed_mps)
      .Abs("v2_mps", m.v2_mps(), e.max_abs_speed_mps)
      .Abs("w2_mps", m.w2_mps(), e.max_abs_speed_mps)
      .Abs("r2_radps", m.r2_radps(), e.max_abs_rate_radps)
      .Abs("heave_acc_mps2", m.heave_acc_mps2(), e.max_abs_accel)
      .Abs("yaw_acc_radps2", m.yaw_acc_radps2(), e.max_abs_accel)
      .Abs("deck_roll_rad", m.deck_roll_rad(), e.max_abs_deck_tilt_rad)
      .Abs("deck_pitch_rad", m.deck_pitch_rad(), e.max_abs_deck_tilt_rad)
      .Abs("deck_roll_rate_radps", m.deck_roll_rate_radps(), e.max_abs_rate_radps)
      .Abs("deck_pitch_rate_radps", m.deck_pitch_rate_radps(), e.max_abs_rate_radps)
      .AbsAll("truth_d_tf_N", m.truth_d_tf_N(), 1e6)
      .Abs("truth_d_t4_Nm", m.truth_d_t4_Nm(), 1e6)
      .AbsAll("truth_sensor_error", m.truth_sensor_error(), 1e6);
  return c.problem();
}

inline std::optional<FieldProblem> CheckFields(const msg::VesselTruth& m,
                                               const ValidationLimits& l) {
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.AbsAll("d_tf_N", m.d_tf_N(), 1e6)
      .Abs("d_t4_Nm", m.d_t4_Nm(), 1e6)
      .AbsAll("sensor_error", m.sensor_error(), 1e6);
  return c.problem();
}

inline std::optional<FieldProblem> CheckFields(const msg::QuadrotorState& m,
                                               const ValidationLimits& l) {
  const sim::SampleEnvelope& e = l.envelope;
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.Abs("p_E_m[0]", m.p_E_m()[0], e.max_abs_position_m)
      .Abs("p_E_m[1]", m.p_E_m()[1], e.max_abs_position_m)
      .Abs("p_E_m[2]", m.p_E_m()[2], e.max_abs_altitude_m)
      .Abs("eta_rad[0]", m.eta_rad()[0], e.max_abs_tilt_rad)
      .Abs("eta_rad[1]", m.eta_rad()[1], e.max_abs_tilt_rad)
      .Abs("eta_rad[2]", m.eta_rad()[2], e.max_abs_heading_rad)
      .AbsAll("V_B_mps", m.V_B_mps(), e.max_abs_speed_mps)
      .AbsAll("Omega_B_radps", m.Omega_B_radps(), e.max_abs_rate_radps)
      .AbsAll("truth_d_f_N", m.truth_d_f_N(), 1e6)
      .AbsAll("truth_d_m_Nm", m.truth_d_m_Nm(), 1e6);
  if (!c.problem() && m.command_seq() != ~std::uint64_t{0} && m.command_seq() > m.stamp().seq()) {
    return FieldProblem{Refusal::kOutOfEnvelope,
                        "command_seq = " + std::to_string(m.command_seq()) +
                            " (a command of a later step than the state's " +
                            std::to_string(m.stamp().seq()) + ")"};
  }
  return c.problem();
}

inline std::optional<FieldProblem> CheckFields(const msg::QuadrotorTruth& m,
                                               const ValidationLimits& l) {
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.AbsAll("d_f_N", m.d_f_N(), 1e6).AbsAll("d_m_Nm", m.d_m_Nm(), 1e6);
  return c.problem();
}

inline std::optional<FieldProblem> CheckFields(const msg::DisturbanceEstimate& m,
                                               const ValidationLimits& l) {
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.AbsAll("Dhat", m.Dhat(), l.envelope.max_abs_estimate)
      .AbsAll("z", m.z(), l.envelope.max_abs_estimate);
  return c.problem();
}

inline std::optional<FieldProblem> CheckFields(const msg::ControlCommand& m,
                                               const ValidationLimits& l) {
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.AbsAll("U0", m.U0(), l.envelope.max_abs_U0);
  static const char* kU[4] = {"U[0]", "U[1]", "U[2]", "U[3]"};
  for (int i = 0; i < 4; ++i) {
    const double tol = 1e-9 * std::max(1.0, std::abs(l.bounds.upper[i]));
    c.Within(kU[i], m.U()[i], l.bounds.lower[i] - tol, l.bounds.upper[i] + tol);
  }
  c.Within("F_total_N", m.F_total_N(), 0.0, 1e6).AbsAll("M_B_Nm", m.M_B_Nm(), 1e6);
  return c.problem();
}

inline std::optional<FieldProblem> CheckFields(const msg::LandingStatus& m,
                                               const ValidationLimits& l) {
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  c.AbsAll("e1", m.e1(), 1e9)
      .AbsAll("e2", m.e2(), 1e9)
      .Within("flight_mode", m.flight_mode(), 0, 3)
      .Within("landing_phase", m.landing_phase(), 0, 5)
      .Within("forecast_horizon_s", m.forecast_horizon_s(), 0.0, 1e6)
      .Within("forecast_heave_m", m.forecast_heave_m(), -1e6, 1e6)
      .Within("forecast_heave_rate_mps", m.forecast_heave_rate_mps(), -1e6, 1e6)
      .Within("forecast_deck_roll_rad", m.forecast_deck_roll_rad(), -1e3, 1e3)
      .Within("forecast_deck_pitch_rad", m.forecast_deck_pitch_rad(), -1e3, 1e3);
  return c.problem();
}

}  // namespace shipland::dds
