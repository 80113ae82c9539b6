#include "shipland/recording/codecs.hpp"

#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "shipland/dds/topics.hpp"

namespace shipland::recording {

namespace {

namespace topics = shipland::dds::topics;

// A stored number as the field's type: integers and booleans from whatever a file holds (NaN,
// 1e300) without an out-of-range conversion: NaN is 0, others are clamped to the type's range.
template <typename T>
T ToField(double v) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(v);
  } else if constexpr (std::is_same_v<T, bool>) {
    return v != 0.0 && !std::isnan(v);
  } else {
    if (std::isnan(v)) return T{0};
    constexpr double lo = static_cast<double>(std::numeric_limits<T>::min());
    constexpr double hi = static_cast<double>(std::numeric_limits<T>::max());
    if (v <= lo) return std::numeric_limits<T>::min();
    if (v >= hi) return std::numeric_limits<T>::max();  // hi may round up past the maximum
    return static_cast<T>(v);
  }
}

// One double member: getter and setter through the generated accessors.
#define SHIPLAND_SCALAR(T, member)                                                   \
  Field<T> {                                                                         \
#member, [](const T& m) { return static_cast<double>(m.member()); },               \
        [](T& m, double v) { m.member(ToField<std::decay_t<decltype(m.member())>>(v)); }, \
        std::is_floating_point_v<std::decay_t<decltype(std::declval<T&>().member())>> \
  }

template <typename T, typename Get, typename Ref>
void AddArray(std::vector<Field<T>>& out, const std::string& name, std::size_t n, Get get,
              Ref ref) {
  for (std::size_t i = 0; i < n; ++i) {
    using Element = std::decay_t<decltype(get(std::declval<const T&>())[0])>;
    out.push_back(Field<T>{name + "_" + std::to_string(i),
                           [get, i](const T& m) { return static_cast<double>(get(m)[i]); },
                           [ref, i](T& m, double v) {
                             auto& a = ref(m);
                             a[i] = ToField<std::decay_t<decltype(a[i])>>(v);
                           },
                           std::is_floating_point_v<Element>});
  }
}

#define SHIPLAND_ARRAY(T, out, member, n)                                    \
  AddArray<T>(                                                               \
      out, #member, n, [](const T& m) -> const auto& { return m.member(); }, \
      [](T & m) -> auto& { return m.member(); })

// The stamp's instance (which instance of its component wrote the sample, docs/standby.md),
// last among the fields: a recording made before it reads as instance 0.
template <typename T>
Field<T> InstanceField() {
  return Field<T>{"instance", [](const T& m) { return static_cast<double>(m.stamp().instance()); },
                  [](T& m, double v) { m.stamp().instance(ToField<std::uint16_t>(v)); }, false};
}

}  // namespace

const Codec<msg::VesselState>& VesselStateCodec() {
  using T = msg::VesselState;
  static const Codec<T> c = [] {
    Codec<T> k{"vessel_state", topics::kVesselState, "shipland::msg::VesselState", {}};
    k.fields = {SHIPLAND_SCALAR(T, x2_m),
                SHIPLAND_SCALAR(T, y2_m),
                SHIPLAND_SCALAR(T, z2_m),
                SHIPLAND_SCALAR(T, psi2_rad),
                SHIPLAND_SCALAR(T, u2_mps),
                SHIPLAND_SCALAR(T, v2_mps),
                SHIPLAND_SCALAR(T, w2_mps),
                SHIPLAND_SCALAR(T, r2_radps),
                SHIPLAND_SCALAR(T, heave_acc_mps2),
                SHIPLAND_SCALAR(T, yaw_acc_radps2),
                SHIPLAND_SCALAR(T, deck_roll_rad),
                SHIPLAND_SCALAR(T, deck_pitch_rad),
                SHIPLAND_SCALAR(T, deck_roll_rate_radps),
                SHIPLAND_SCALAR(T, deck_pitch_rate_radps)};
    k.fields.push_back(InstanceField<T>());
    return k;
  }();
  return c;
}

const Codec<msg::VesselTruth>& VesselTruthCodec() {
  using T = msg::VesselTruth;
  static const Codec<T> c = [] {
    Codec<T> k{"vessel_truth", topics::kVesselTruth, "shipland::msg::VesselTruth", {}};
    SHIPLAND_ARRAY(T, k.fields, d_tf_N, 3);
    k.fields.push_back(SHIPLAND_SCALAR(T, d_t4_Nm));
    SHIPLAND_ARRAY(T, k.fields, sensor_error, 7);
    k.fields.push_back(InstanceField<T>());
    return k;
  }();
  return c;
}

const Codec<msg::QuadrotorState>& QuadrotorStateCodec() {
  using T = msg::QuadrotorState;
  static const Codec<T> c = [] {
    Codec<T> k{"quadrotor_state", topics::kQuadrotorState, "shipland::msg::QuadrotorState", {}};
    SHIPLAND_ARRAY(T, k.fields, p_E_m, 3);
    SHIPLAND_ARRAY(T, k.fields, eta_rad, 3);
    SHIPLAND_ARRAY(T, k.fields, V_B_mps, 3);
    SHIPLAND_ARRAY(T, k.fields, Omega_B_radps, 3);
    k.fields.push_back(SHIPLAND_SCALAR(T, command_seq));
    k.fields.push_back(SHIPLAND_SCALAR(T, autopilot_hold));
    k.fields.push_back(SHIPLAND_SCALAR(T, on_deck));
    k.fields.push_back(InstanceField<T>());
    return k;
  }();
  return c;
}

const Codec<msg::QuadrotorTruth>& QuadrotorTruthCodec() {
  using T = msg::QuadrotorTruth;
  static const Codec<T> c = [] {
    Codec<T> k{"quadrotor_truth", topics::kQuadrotorTruth, "shipland::msg::QuadrotorTruth", {}};
    SHIPLAND_ARRAY(T, k.fields, d_f_N, 3);
    SHIPLAND_ARRAY(T, k.fields, d_m_Nm, 3);
    k.fields.push_back(InstanceField<T>());
    return k;
  }();
  return c;
}

const Codec<msg::DisturbanceEstimate>& DisturbanceEstimateCodec() {
  using T = msg::DisturbanceEstimate;
  static const Codec<T> c = [] {
    Codec<T> k{"disturbance_estimate",
               topics::kDisturbanceEstimate,
               "shipland::msg::DisturbanceEstimate",
               {}};
    SHIPLAND_ARRAY(T, k.fields, Dhat, 4);
    SHIPLAND_ARRAY(T, k.fields, z, 4);
    SHIPLAND_ARRAY(T, k.fields, next_base, 4);
    SHIPLAND_ARRAY(T, k.fields, next_gain, 4);
    k.fields.push_back(SHIPLAND_SCALAR(T, next_command_seq));
    k.fields.push_back(InstanceField<T>());
    return k;
  }();
  return c;
}

const Codec<msg::ControlCommand>& ControlCommandCodec() {
  using T = msg::ControlCommand;
  static const Codec<T> c = [] {
    Codec<T> k{"control_command", topics::kControlCommand, "shipland::msg::ControlCommand", {}};
    SHIPLAND_ARRAY(T, k.fields, U0, 4);
    SHIPLAND_ARRAY(T, k.fields, U, 4);
    SHIPLAND_ARRAY(T, k.fields, saturated, 4);
    k.fields.push_back(SHIPLAND_SCALAR(T, F_total_N));
    SHIPLAND_ARRAY(T, k.fields, M_B_Nm, 3);
    k.fields.push_back(SHIPLAND_SCALAR(T, state_publish_steady_ns));
    k.fields.push_back(InstanceField<T>());
    return k;
  }();
  return c;
}

const Codec<msg::LandingStatus>& LandingStatusCodec() {
  using T = msg::LandingStatus;
  static const Codec<T> c = [] {
    Codec<T> k{"landing_status", topics::kLandingStatus, "shipland::msg::LandingStatus", {}};
    SHIPLAND_ARRAY(T, k.fields, e1, 4);
    SHIPLAND_ARRAY(T, k.fields, e2, 4);
    k.fields.push_back(SHIPLAND_SCALAR(T, within_touchdown_band));
    k.fields.push_back(SHIPLAND_SCALAR(T, flight_mode));
    k.fields.push_back(SHIPLAND_SCALAR(T, landing_phase));
    k.fields.push_back(SHIPLAND_SCALAR(T, vessel_seq));
    k.fields.push_back(SHIPLAND_SCALAR(T, estimate_seq));
    SHIPLAND_ARRAY(T, k.fields, Dhat, 4);
    k.fields.push_back(SHIPLAND_SCALAR(T, forecast_valid));
    k.fields.push_back(SHIPLAND_SCALAR(T, forecast_horizon_s));
    k.fields.push_back(SHIPLAND_SCALAR(T, forecast_heave_m));
    k.fields.push_back(SHIPLAND_SCALAR(T, forecast_heave_rate_mps));
    k.fields.push_back(SHIPLAND_SCALAR(T, forecast_deck_roll_rad));
    k.fields.push_back(SHIPLAND_SCALAR(T, forecast_deck_pitch_rad));
    k.fields.push_back(InstanceField<T>());
    return k;
  }();
  return c;
}

}  // namespace shipland::recording
