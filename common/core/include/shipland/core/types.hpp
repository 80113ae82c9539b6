// Fixed-size linear-algebra types shared by the core. Nothing here allocates.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace shipland::core {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Mat4 = Eigen::Matrix<double, 4, 4>;

// Skew-symmetric matrix S(w) with S(w) v = w x v (Section II-A).
inline Mat3 Skew(const Vec3& w) {
  Mat3 s;
  s << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return s;
}

}  // namespace shipland::core
