#include "shipland/dds/fields.hpp"

#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>

namespace shipland::dds {

namespace {

using Kind = FieldRule::Kind;
using Env = sim::SampleEnvelope;

// A stored number as the field's type: integers and booleans from whatever a file or a command
// line holds (NaN, 1e300) without an out-of-range conversion: NaN is 0, others are clamped to
// the type's range.
template <typename V>
V ToField(double v) {
  if constexpr (std::is_floating_point_v<V>) {
    return static_cast<V>(v);
  } else if constexpr (std::is_same_v<V, bool>) {
    return v != 0.0 && !std::isnan(v);
  } else {
    if (std::isnan(v)) return V{0};
    constexpr double lo = static_cast<double>(std::numeric_limits<V>::min());
    constexpr double hi = static_cast<double>(std::numeric_limits<V>::max());
    if (v <= lo) return std::numeric_limits<V>::min();
    if (v >= hi) return std::numeric_limits<V>::max();  // hi may round up past the maximum
    return static_cast<V>(v);
  }
}

FieldRule None() {
  return FieldRule{};
}
FieldRule Abs(double Env::*figure) {
  return FieldRule{Kind::kAbs, figure, 0.0, 0.0};
}
FieldRule AbsAtMost(double hi) {
  return FieldRule{Kind::kAbs, nullptr, 0.0, hi};
}
FieldRule Within(double lo, double hi) {
  return FieldRule{Kind::kWithin, nullptr, lo, hi};
}
FieldRule Input() {
  return FieldRule{Kind::kInput, nullptr, 0.0, 0.0};
}

// A type's table as it is written: scalars and arrays in the IDL's order.
template <typename T>
class Table {
 public:
  using Read = double (*)(const T&, std::size_t);
  using Write = void (*)(T&, std::size_t, double);

  // The fields from here on are (not) columns of the type's recording table.
  void Columns(bool on) { column_ = on; }

  void Scalar(const char* name, FieldRule rule, Read read, Write write, bool real) {
    fields_.push_back(Field<T>{name, name, 0, read, write, real, column_, rule});
  }
  // One rule for every element, or one per element.
  void Array(const char* name, std::size_t n, std::initializer_list<FieldRule> rules, Read read,
             Write write, bool real) {
    if (rules.size() != 1 && rules.size() != n) {
      throw std::logic_error(std::string("field table: ") + name + " has " + std::to_string(n) +
                             " elements and " + std::to_string(rules.size()) + " rules");
    }
    for (std::size_t i = 0; i < n; ++i) {
      const FieldRule rule = rules.size() == 1 ? *rules.begin() : *(rules.begin() + i);
      fields_.push_back(Field<T>{std::string(name) + "_" + std::to_string(i),
                                 std::string(name) + "[" + std::to_string(i) + "]", i, read, write,
                                 real, column_, rule});
    }
  }
  // The stamp's instance (which instance of its component wrote the sample, docs/standby.md),
  // last: a recording made before it reads as instance 0.
  std::vector<Field<T>> Done() {
    fields_.push_back(
        Field<T>{"instance", "stamp.instance", 0,
                 [](const T& m, std::size_t) { return static_cast<double>(m.stamp().instance()); },
                 [](T& m, std::size_t, double v) { m.stamp().instance(ToField<std::uint16_t>(v)); },
                 false, true, None()});
    return std::move(fields_);
  }

 private:
  std::vector<Field<T>> fields_;
  bool column_ = true;
};

template <typename T, typename M>
constexpr bool kReal = std::is_floating_point_v<std::decay_t<M>>;

}  // namespace

// A scalar member `m` of T with its rule.
#define SHIPLAND_SCALAR(m, rule)                                                           \
  t.Scalar(                                                                                \
      #m, rule, [](const T& s, std::size_t) { return static_cast<double>(s.m()); },        \
      [](T& s, std::size_t, double v) { s.m(ToField<std::decay_t<decltype(s.m())>>(v)); }, \
      kReal<T, decltype(std::declval<const T&>().m())>)

// An array member `m` of T (its length from the IDL's type) with one rule, or one per element.
#define SHIPLAND_ARRAY(m, ...)                                                                    \
  t.Array(                                                                                        \
      #m, std::tuple_size_v<std::decay_t<decltype(std::declval<const T&>().m())>>, {__VA_ARGS__}, \
      [](const T& s, std::size_t i) { return static_cast<double>(s.m()[i]); },                    \
      [](T& s, std::size_t i, double v) {                                                         \
        auto& a = s.m();                                                                          \
        a[i] = ToField<std::decay_t<decltype(a[i])>>(v);                                          \
      },                                                                                          \
      kReal<T, decltype(std::declval<const T&>().m()[0])>)

namespace {

// Simulation truth and the other figures with no envelope of their own: finite, and under a
// bound no physical value reaches.
constexpr double kLarge = 1e6;

std::vector<Field<msg::VesselState>> VesselStateFields() {
  using T = msg::VesselState;
  Table<T> t;
  SHIPLAND_SCALAR(x2_m, Abs(&Env::max_abs_position_m));
  SHIPLAND_SCALAR(y2_m, Abs(&Env::max_abs_position_m));
  SHIPLAND_SCALAR(z2_m, Abs(&Env::max_abs_heave_m));
  SHIPLAND_SCALAR(psi2_rad, Abs(&Env::max_abs_heading_rad));
  SHIPLAND_SCALAR(u2_mps, Abs(&Env::max_abs_speed_mps));
  SHIPLAND_SCALAR(v2_mps, Abs(&Env::max_abs_speed_mps));
  SHIPLAND_SCALAR(w2_mps, Abs(&Env::max_abs_speed_mps));
  SHIPLAND_SCALAR(r2_radps, Abs(&Env::max_abs_rate_radps));
  SHIPLAND_SCALAR(heave_acc_mps2, Abs(&Env::max_abs_accel));
  SHIPLAND_SCALAR(yaw_acc_radps2, Abs(&Env::max_abs_accel));
  SHIPLAND_SCALAR(deck_roll_rad, Abs(&Env::max_abs_deck_tilt_rad));
  SHIPLAND_SCALAR(deck_pitch_rad, Abs(&Env::max_abs_deck_tilt_rad));
  SHIPLAND_SCALAR(deck_roll_rate_radps, Abs(&Env::max_abs_rate_radps));
  SHIPLAND_SCALAR(deck_pitch_rate_radps, Abs(&Env::max_abs_rate_radps));
  t.Columns(false);  // the recording's VesselTruth
  SHIPLAND_ARRAY(truth_d_tf_N, AbsAtMost(kLarge));
  SHIPLAND_SCALAR(truth_d_t4_Nm, AbsAtMost(kLarge));
  SHIPLAND_ARRAY(truth_sensor_error, AbsAtMost(kLarge));
  return t.Done();
}

std::vector<Field<msg::VesselTruth>> VesselTruthFields() {
  using T = msg::VesselTruth;
  Table<T> t;
  SHIPLAND_ARRAY(d_tf_N, AbsAtMost(kLarge));
  SHIPLAND_SCALAR(d_t4_Nm, AbsAtMost(kLarge));
  SHIPLAND_ARRAY(sensor_error, AbsAtMost(kLarge));
  return t.Done();
}

std::vector<Field<msg::QuadrotorState>> QuadrotorStateFields() {
  using T = msg::QuadrotorState;
  Table<T> t;
  SHIPLAND_ARRAY(p_E_m, Abs(&Env::max_abs_position_m), Abs(&Env::max_abs_position_m),
                 Abs(&Env::max_abs_altitude_m));
  SHIPLAND_ARRAY(eta_rad, Abs(&Env::max_abs_tilt_rad), Abs(&Env::max_abs_tilt_rad),
                 Abs(&Env::max_abs_heading_rad));
  SHIPLAND_ARRAY(V_B_mps, Abs(&Env::max_abs_speed_mps));
  SHIPLAND_ARRAY(Omega_B_radps, Abs(&Env::max_abs_rate_radps));
  SHIPLAND_SCALAR(command_seq, None());  // against the stamp's seq: CheckFields
  SHIPLAND_SCALAR(autopilot_hold, None());
  SHIPLAND_SCALAR(on_deck, None());
  t.Columns(false);  // the recording's QuadrotorTruth
  SHIPLAND_ARRAY(truth_d_f_N, AbsAtMost(kLarge));
  SHIPLAND_ARRAY(truth_d_m_Nm, AbsAtMost(kLarge));
  return t.Done();
}

std::vector<Field<msg::QuadrotorTruth>> QuadrotorTruthFields() {
  using T = msg::QuadrotorTruth;
  Table<T> t;
  SHIPLAND_ARRAY(d_f_N, AbsAtMost(kLarge));
  SHIPLAND_ARRAY(d_m_Nm, AbsAtMost(kLarge));
  return t.Done();
}

std::vector<Field<msg::DisturbanceEstimate>> DisturbanceEstimateFields() {
  using T = msg::DisturbanceEstimate;
  Table<T> t;
  SHIPLAND_ARRAY(Dhat, Abs(&Env::max_abs_estimate));
  SHIPLAND_ARRAY(z, Abs(&Env::max_abs_estimate));
  SHIPLAND_ARRAY(next_base, None());
  SHIPLAND_ARRAY(next_gain, None());
  SHIPLAND_SCALAR(next_command_seq, None());
  return t.Done();
}

std::vector<Field<msg::ControlCommand>> ControlCommandFields() {
  using T = msg::ControlCommand;
  Table<T> t;
  SHIPLAND_ARRAY(U0, Abs(&Env::max_abs_U0));
  SHIPLAND_ARRAY(U, Input());
  SHIPLAND_ARRAY(saturated, None());
  SHIPLAND_SCALAR(F_total_N, Within(0.0, kLarge));
  SHIPLAND_ARRAY(M_B_Nm, AbsAtMost(kLarge));
  SHIPLAND_SCALAR(state_publish_steady_ns, None());
  return t.Done();
}

std::vector<Field<msg::LandingStatus>> LandingStatusFields() {
  using T = msg::LandingStatus;
  Table<T> t;
  SHIPLAND_ARRAY(e1, AbsAtMost(1e9));
  SHIPLAND_ARRAY(e2, AbsAtMost(1e9));
  SHIPLAND_SCALAR(within_touchdown_band, None());
  SHIPLAND_SCALAR(flight_mode, Within(0, 3));    // TRACKING .. ABORT
  SHIPLAND_SCALAR(landing_phase, Within(0, 5));  // NONE .. WAVE_OFF
  SHIPLAND_SCALAR(vessel_seq, None());
  SHIPLAND_SCALAR(estimate_seq, None());
  SHIPLAND_ARRAY(Dhat, None());
  SHIPLAND_SCALAR(forecast_valid, None());
  SHIPLAND_SCALAR(forecast_horizon_s, Within(0.0, kLarge));
  SHIPLAND_SCALAR(forecast_heave_m, Within(-kLarge, kLarge));
  SHIPLAND_SCALAR(forecast_heave_rate_mps, Within(-kLarge, kLarge));
  SHIPLAND_SCALAR(forecast_deck_roll_rad, Within(-1e3, 1e3));
  SHIPLAND_SCALAR(forecast_deck_pitch_rad, Within(-1e3, 1e3));
  SHIPLAND_SCALAR(deck_estimated, None());
  SHIPLAND_ARRAY(deck_estimate, AbsAtMost(kLarge));
  SHIPLAND_ARRAY(deck_estimate_sd, Within(0.0, kLarge));
  SHIPLAND_ARRAY(horizontal_dhat, AbsAtMost(kLarge));
  return t.Done();
}

// Built before main (the readers' first sample allocates nothing).
const std::vector<Field<msg::VesselState>> kVesselState = VesselStateFields();
const std::vector<Field<msg::VesselTruth>> kVesselTruth = VesselTruthFields();
const std::vector<Field<msg::QuadrotorState>> kQuadrotorState = QuadrotorStateFields();
const std::vector<Field<msg::QuadrotorTruth>> kQuadrotorTruth = QuadrotorTruthFields();
const std::vector<Field<msg::DisturbanceEstimate>> kDisturbanceEstimate =
    DisturbanceEstimateFields();
const std::vector<Field<msg::ControlCommand>> kControlCommand = ControlCommandFields();
const std::vector<Field<msg::LandingStatus>> kLandingStatus = LandingStatusFields();

}  // namespace

#undef SHIPLAND_SCALAR
#undef SHIPLAND_ARRAY

template <>
const std::vector<Field<msg::VesselState>>& FieldsOf() {
  return kVesselState;
}
template <>
const std::vector<Field<msg::VesselTruth>>& FieldsOf() {
  return kVesselTruth;
}
template <>
const std::vector<Field<msg::QuadrotorState>>& FieldsOf() {
  return kQuadrotorState;
}
template <>
const std::vector<Field<msg::QuadrotorTruth>>& FieldsOf() {
  return kQuadrotorTruth;
}
template <>
const std::vector<Field<msg::DisturbanceEstimate>>& FieldsOf() {
  return kDisturbanceEstimate;
}
template <>
const std::vector<Field<msg::ControlCommand>>& FieldsOf() {
  return kControlCommand;
}
template <>
const std::vector<Field<msg::LandingStatus>>& FieldsOf() {
  return kLandingStatus;
}

}  // namespace shipland::dds
