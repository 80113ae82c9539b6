// The one table of every per-step sample type's fields (idl/ShiplandTypes.idl), in the IDL's
// order: each number's name, how to read and write it, whether it is a column of the type's
// recording table, and the rule every reader checks it by. Validation (field_checks.hpp)
// iterates it, the recorder and the exports name their columns from it (recording/codecs.hpp),
// and `shipland inject --set FIELD=VALUE` finds a field in it. A field added to the IDL is
// added here once; tests/unit/test_fields.cpp fails while a member of the IDL is missing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ShiplandTypes.h"
#include "shipland/sim/failsafe.hpp"

namespace shipland::dds {

// What a reader allows of a field (FieldCheck in field_checks.hpp applies it).
struct FieldRule {
  enum class Kind : std::uint8_t {
    kNone,    // not checked (a sequence number, a flag, a time of the writer's clock)
    kAbs,     // finite, |v| <= the envelope's figure (or `hi` where there is none)
    kWithin,  // finite, lo <= v <= hi
    kInput,   // finite, inside the saturation bounds of its input (10), index = the input
  };
  Kind kind = Kind::kNone;
  double sim::SampleEnvelope::*envelope = nullptr;  // kAbs: scenario key failsafe.envelope
  double lo = 0.0;
  double hi = 0.0;
};

// One number of a sample: a scalar member, or one element of an array member.
template <typename T>
struct Field {
  std::string name;       // the recording's column and inject's FIELD: "z2_m", "p_E_m_2"
  std::string label;      // in a refusal: "z2_m", "p_E_m[2]"
  std::size_t index = 0;  // the element of an array member (0 for a scalar)
  double (*read)(const T&, std::size_t) = nullptr;
  void (*write)(T&, std::size_t, double) = nullptr;
  bool real = true;    // a floating-point member (else an integer or a boolean, stored as a number)
  bool column = true;  // a column of the type's recording table (a truth field is in its own)
  FieldRule rule;

  double get(const T& m) const { return read(m, index); }
  // From any double (NaN, 1e300): an integer or boolean member is clamped to its type's range.
  void set(T& m, double v) const { write(m, index, v); }
};

// Every field of a type, in the IDL's order; the stamp's instance last (its other members are
// the store's own columns).
template <typename T>
const std::vector<Field<T>>& FieldsOf();

template <>
const std::vector<Field<msg::VesselState>>& FieldsOf();
template <>
const std::vector<Field<msg::VesselTruth>>& FieldsOf();
template <>
const std::vector<Field<msg::QuadrotorState>>& FieldsOf();
template <>
const std::vector<Field<msg::QuadrotorTruth>>& FieldsOf();
template <>
const std::vector<Field<msg::DisturbanceEstimate>>& FieldsOf();
template <>
const std::vector<Field<msg::ControlCommand>>& FieldsOf();
template <>
const std::vector<Field<msg::LandingStatus>>& FieldsOf();

// The field of that name (Field::name), or nullptr.
template <typename T>
const Field<T>* FindField(const std::string& name) {
  for (const auto& f : FieldsOf<T>()) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

}  // namespace shipland::dds
