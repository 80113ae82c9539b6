#include "shipland/core/checks.hpp"

#include <cmath>
#include <sstream>

namespace shipland::core {

namespace {
[[noreturn]] void Refuse(const std::string& name, double v, const char* rule) {
  std::ostringstream os;
  os.precision(17);
  os << name << ": " << v << " is not allowed: must be " << rule;
  throw ParameterError(os.str());
}
std::string At(const char* name, int i) {
  return std::string(name) + "[" + std::to_string(i) + "]";
}
template <typename V, typename F>
void Each(const char* name, const V& v, F check) {
  for (int i = 0; i < v.size(); ++i) check(At(name, i), v[i]);
}
}  // namespace

void RequirePositive(const char* name, double v) {
  if (!(std::isfinite(v) && v > 0.0)) Refuse(name, v, "finite and > 0");
}
void RequireNonNegative(const char* name, double v) {
  if (!(std::isfinite(v) && v >= 0.0)) Refuse(name, v, "finite and >= 0");
}
void RequireFinite(const char* name, double v) {
  if (!std::isfinite(v)) Refuse(name, v, "finite");
}
void RequirePositive(const char* name, const Vec3& v) {
  Each(name, v, [](const std::string& n, double x) { RequirePositive(n.c_str(), x); });
}
void RequirePositive(const char* name, const Vec4& v) {
  Each(name, v, [](const std::string& n, double x) { RequirePositive(n.c_str(), x); });
}
void RequireNonNegative(const char* name, const Vec3& v) {
  Each(name, v, [](const std::string& n, double x) { RequireNonNegative(n.c_str(), x); });
}
void RequireFinite(const char* name, const Vec3& v) {
  Each(name, v, [](const std::string& n, double x) { RequireFinite(n.c_str(), x); });
}
void RequireFinite(const char* name, const Vec4& v) {
  Each(name, v, [](const std::string& n, double x) { RequireFinite(n.c_str(), x); });
}
void RequireOrdered(const char* name, const Vec4& lower, const Vec4& upper) {
  const std::string lo = std::string(name) + ".lower", up = std::string(name) + ".upper";
  RequireFinite(lo.c_str(), lower);
  RequireFinite(up.c_str(), upper);
  for (int i = 0; i < 4; ++i) {
    if (lower[i] > upper[i]) {
      std::ostringstream os;
      os.precision(17);
      os << lo << "[" << i << "]: " << lower[i] << " is not allowed: must be <= " << up << "[" << i
         << "] = " << upper[i];
      throw ParameterError(os.str());
    }
  }
}

}  // namespace shipland::core
