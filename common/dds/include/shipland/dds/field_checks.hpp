// The field rules of every per-step sample type: each field finite and inside the physical
// envelope of its type (scenario key failsafe.envelope) as its table says (dds/fields.hpp), the
// stamp's time that of its step. A problem names the field, its value and what is allowed
// (dds/validation.hpp: the whole gate).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <type_traits>

#include "ShiplandTypes.h"
#include "shipland/dds/endpoints_common.hpp"
#include "shipland/dds/fields.hpp"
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
  // A field's rule of its table (dds/fields.hpp).
  FieldCheck& Apply(const char* name, double v, const FieldRule& rule, std::size_t index,
                    const ValidationLimits& l) {
    switch (rule.kind) {
      case FieldRule::Kind::kNone:
        return *this;
      case FieldRule::Kind::kAbs:
        return Abs(name, v, rule.envelope != nullptr ? l.envelope.*rule.envelope : rule.hi);
      case FieldRule::Kind::kWithin:
        return Within(name, v, rule.lo, rule.hi);
      case FieldRule::Kind::kInput: {
        // The saturation bounds of (10), with a rounding's tolerance.
        const double tol = 1e-9 * std::max(1.0, std::abs(l.bounds.upper[index]));
        return Within(name, v, l.bounds.lower[index] - tol, l.bounds.upper[index] + tol);
      }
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

// The field rules of a sample type: its stamp, then each field of its table (dds/fields.hpp) in
// the IDL's order, and the rules between fields; the first problem is the sample's.
template <typename T>
std::optional<FieldProblem> CheckFields(const T& m, const ValidationLimits& l) {
  detail::FieldCheck c;
  detail::CheckStamp(c, m.stamp(), l);
  for (const Field<T>& f : FieldsOf<T>()) {
    if (c.problem()) break;
    c.Apply(f.label.c_str(), f.get(m), f.rule, f.index, l);
  }
  if constexpr (std::is_same_v<T, msg::QuadrotorState>) {
    if (!c.problem() && m.command_seq() != ~std::uint64_t{0} && m.command_seq() > m.stamp().seq()) {
      return FieldProblem{Refusal::kOutOfEnvelope,
                          "command_seq = " + std::to_string(m.command_seq()) +
                              " (a command of a later step than the state's " +
                              std::to_string(m.stamp().seq()) + ")"};
    }
  }
  return c.problem();
}

}  // namespace shipland::dds
