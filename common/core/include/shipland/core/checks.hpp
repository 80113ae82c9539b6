// Parameter checks for the core's constructors: a model built from parameters it cannot run
// with throws ParameterError naming the parameter, the value and what is allowed, whoever
// built it (the scenario reader checks the same, with file and line, before it gets here).
#pragma once

#include <stdexcept>
#include <string>

#include "shipland/core/types.hpp"

namespace shipland::core {

class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Each throws ParameterError("<name>: <value> is not allowed: must be <rule>").
void RequirePositive(const char* name, double v);
void RequireNonNegative(const char* name, double v);
void RequireFinite(const char* name, double v);
// Element-wise, naming the element: "QuadrotorParams.inertia_kgm2[2]".
void RequirePositive(const char* name, const Vec3& v);
void RequirePositive(const char* name, const Vec4& v);
void RequireNonNegative(const char* name, const Vec3& v);
void RequireFinite(const char* name, const Vec3& v);
void RequireFinite(const char* name, const Vec4& v);
// lower[i] <= upper[i] for every i, both finite.
void RequireOrdered(const char* name, const Vec4& lower, const Vec4& upper);

}  // namespace shipland::core
