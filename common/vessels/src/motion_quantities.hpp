// The quantities of a vessel motion stream (private to shipland_motion): each one's name in a
// CSV log's header, its units with their factor to SI, whether a log must have it, and the
// envelope every reader holds it to.
#pragma once

#include <cstddef>
#include <vector>

namespace shipland::vessels::detail {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFt = 0.3048;
constexpr double kKnot = 1852.0 / 3600.0;
constexpr double kDeg = kPi / 180.0;

struct Unit {
  const char* name;
  double to_si;
};

enum Quantity {
  kT,
  kX,
  kY,
  kHeave,
  kHeading,
  kSurge,
  kSway,
  kHeaveRate,
  kYawRate,
  kHeaveAcc,
  kYawAcc,
  kRoll,
  kPitch,
  kRollRate,
  kPitchRate,
  kCount
};

struct QuantitySpec {
  const char* name;
  std::vector<Unit> units;
  bool required;
  // |value| in SI units at most this: the defaults of failsafe.envelope (sim/failsafe.hpp),
  // beyond which every reader refuses a VesselState anyway; for t, a 30-year log.
  double max_abs;
};

const std::vector<QuantitySpec>& Specs();

// Unwraps angles in place (each step taken within +-pi, the whole turns carried on); stops at
// the first beyond limit, whose index goes to *beyond (else v.size()). Returns the wraps.
int UnwrapAngles(std::vector<double>& v, double limit, std::size_t* beyond);

}  // namespace shipland::vessels::detail
