#include "shipland/core/quadrotor.hpp"

#include <cmath>

#include "shipland/core/checks.hpp"

namespace shipland::core {

QuadrotorModel::QuadrotorModel(const QuadrotorParams& params) : params_(params) {
  RequirePositive("QuadrotorParams.mass_kg", params.mass_kg);
  RequirePositive("QuadrotorParams.inertia_kgm2", params.inertia_kgm2);
  RequireNonNegative("QuadrotorParams.Kt_Ns_per_m", params.Kt_Ns_per_m);
  RequireNonNegative("QuadrotorParams.Kr_Nms_per_rad", params.Kr_Nms_per_rad);
  RequirePositive("QuadrotorParams.gravity_mps2", params.gravity_mps2);
}

QuadrotorState::Packed QuadrotorState::Pack() const {
  Packed x;
  x << p_E_m, eta_rad, V_B_mps, Omega_B_radps;
  return x;
}

QuadrotorState QuadrotorState::Unpack(const Packed& x) {
  QuadrotorState s;
  s.p_E_m = x.segment<3>(0);
  s.eta_rad = x.segment<3>(3);
  s.V_B_mps = x.segment<3>(6);
  s.Omega_B_radps = x.segment<3>(9);
  return s;
}

namespace {

// Sines and cosines of the Euler angles, computed once and shared by every matrix below.
struct EulerTrig {
  explicit EulerTrig(const Vec3& eta)
      : sf(std::sin(eta.x())),
        cf(std::cos(eta.x())),
        st(std::sin(eta.y())),
        ct(std::cos(eta.y())),
        sp(std::sin(eta.z())),
        cp(std::cos(eta.z())) {}
  double sf, cf, st, ct, sp, cp;
};

Mat3 BodyToEarth(const EulerTrig& a) {
  Mat3 r;
  r << a.cp * a.ct, a.cp * a.st * a.sf - a.sp * a.cf, a.cp * a.st * a.cf + a.sp * a.sf,  //
      a.sp * a.ct, a.sp * a.st * a.sf + a.cp * a.cf, a.sp * a.st * a.cf - a.cp * a.sf,   //
      -a.st, a.ct * a.sf, a.ct * a.cf;
  return r;
}

Mat3 EulerRateMatrix(const EulerTrig& a) {  // (2)
  const double tt = a.st / a.ct;
  Mat3 r;
  r << 1.0, a.sf * tt, a.cf * tt,  //
      0.0, a.cf, -a.sf,            //
      0.0, a.sf / a.ct, a.cf / a.ct;
  return r;
}

}  // namespace

Mat3 BodyToEarth(const Vec3& eta) {
  return BodyToEarth(EulerTrig(eta));
}

Eigen::Matrix<double, 1, 3> AltitudeRow(const Vec3& eta) {
  const double sf = std::sin(eta.x()), cf = std::cos(eta.x());
  const double st = std::sin(eta.y()), ct = std::cos(eta.y());
  return {-st, ct * sf, ct * cf};
}

Mat3 EulerRateMatrix(const Vec3& eta) {
  return EulerRateMatrix(EulerTrig(eta));
}

Mat3 EulerRateMatrixInverse(const Vec3& eta) {
  const double sf = std::sin(eta.x()), cf = std::cos(eta.x());
  const double st = std::sin(eta.y()), ct = std::cos(eta.y());
  Mat3 r;
  r << 1.0, 0.0, -st,    //
      0.0, cf, sf * ct,  //
      0.0, -sf, cf * ct;
  return r;
}

Mat3 EulerRateMatrixInverseDot(const Vec3& eta, const Vec3& eta_dot) {
  const double sf = std::sin(eta.x()), cf = std::cos(eta.x());
  const double st = std::sin(eta.y()), ct = std::cos(eta.y());
  const double fd = eta_dot.x(), td = eta_dot.y();
  Mat3 r;
  r << 0.0, 0.0, -ct * td,                         //
      0.0, -sf * fd, cf * ct * fd - sf * st * td,  //
      0.0, -cf * fd, -sf * ct * fd - cf * st * td;
  return r;
}

QuadrotorState::Packed QuadrotorModel::Derivative(const QuadrotorState::Packed& x,
                                                  const QuadrotorInput& u, const Vec3& d_f,
                                                  const Vec3& d_m) const {
  const Vec3 eta = x.segment<3>(3);
  const Vec3 V = x.segment<3>(6);
  const Vec3 Omega = x.segment<3>(9);
  const EulerTrig trig(eta);
  const Mat3 R = BodyToEarth(trig);
  const Vec3& I = params_.inertia_kgm2;
  const double m = params_.mass_kg;

  // (3): m1 V' + S(Omega) m1 V = F - K_t V - m1 R^T g + d_f
  const Vec3 F(0.0, 0.0, u.F_total_N);
  const Vec3 gravity_B = R.row(2).transpose() * (m * params_.gravity_mps2);  // R^T g
  const Vec3 V_dot =
      (F - params_.Kt_Ns_per_m.cwiseProduct(V) - gravity_B + d_f) / m - Omega.cross(V);
  // (3): I1 Omega' + S(Omega) I1 Omega = T - K_r Omega + d_m
  const Vec3 IOmega = I.cwiseProduct(Omega);
  const Vec3 Omega_dot =
      (u.M_B_Nm - params_.Kr_Nms_per_rad.cwiseProduct(Omega) - Omega.cross(IOmega) + d_m)
          .cwiseQuotient(I);

  QuadrotorState::Packed dx;
  dx.segment<3>(0) = R * V;                          // position; its z row is (1)
  dx.segment<3>(3) = EulerRateMatrix(trig) * Omega;  // (1)
  dx.segment<3>(6) = V_dot;
  dx.segment<3>(9) = Omega_dot;
  return dx;
}

}  // namespace shipland::core
