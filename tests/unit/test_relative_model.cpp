// The relative model (8)-(9): along a simulated trajectory of both vehicles, a finite
// difference of e2 equals f + U + d. This checks that f and d were derived from the plant's
// dynamics, not only typed in.
#include <gtest/gtest.h>

#include "shipland/core/plant.hpp"
#include "shipland/core/relative_model.hpp"

using namespace shipland::core;

TEST(RelativeModel, FiniteDifferenceOfE2EqualsFPlusUPlusD) {
  const QuadrotorParams qp;
  const VesselParams vp;
  QuadrotorDisturbanceParams qd;  // the paper's, noise included (held over the whole run)
  VesselDisturbanceParams vd;
  const double h = 1e-4;
  const int n = 20000;
  QuadrotorPlant quad(qp, qd, n + 1, 3);
  VesselPlant vessel(vp, vd);
  QuadrotorState x1;
  x1.p_E_m.z() = 0.5;
  x1.eta_rad = Vec3(-0.17, 0.17, 0.0);
  x1.V_B_mps = Vec3(0.1, 0.1, 0.1);
  x1.Omega_B_radps = Vec3(0.3, -0.2, 0.4);
  quad.Reset(x1);
  VesselState x2;
  x2.psi2_rad = 2.0;
  x2.u2_mps = 0.3;
  x2.v2_mps = -0.1;
  x2.w2_mps = 0.05;
  x2.r2_radps = 0.1;
  vessel.Reset(x2);
  QuadrotorInput in;
  in.F_total_N = 21.0;
  in.M_B_Nm = Vec3(0.2, -0.1, 0.3);

  std::vector<RelativeState> rel;
  std::vector<Vec4> rhs;
  for (int k = 0; k <= n; ++k) {
    const double t = k * h;
    rel.push_back(ComputeRelative(qp, quad.state(), vessel.Kinematics()));
    const Vec4 U = InputFromThrustTorque(qp, quad.state().eta_rad, in);
    const Vec4 d = ModelDisturbance(qp, vp, quad.state().eta_rad, quad.DisturbanceAt(t),
                                    vessel.DisturbanceAt(t));
    rhs.push_back(rel.back().f + U + d);  // (9)
    vessel.Step(t, h);
    quad.Step(t, h, in);
  }
  Vec4 worst = Vec4::Zero();
  Vec4 scale = Vec4::Zero();
  for (int k = 1; k < n; ++k) {
    const Vec4 fd = (rel[k + 1].e2 - rel[k - 1].e2) / (2 * h);
    worst = worst.cwiseMax((fd - rhs[k]).cwiseAbs());
    scale = scale.cwiseMax(rhs[k].cwiseAbs());
  }
  // Central differences are O(h^2): with h = 1e-4 and accelerations of order 1, 1e-6 is two
  // orders above round-off and the truncation error, and far below any missing term of f or d
  // (the smallest, K_r Omega / I, is about 1e-4 here).
  for (int i = 0; i < 4; ++i) {
    EXPECT_GT(scale[i], 1e-2) << "channel " << i;
    EXPECT_LT(worst[i], 1e-6) << "channel " << i;
  }
}

TEST(RelativeModel, ThrustTorqueRoundTrip) {
  const QuadrotorParams qp;
  const Vec3 eta(0.2, -0.1, 1.0);
  const Vec4 U(9.9, 0.5, -1.0, 2.0);
  const Vec4 back = InputFromThrustTorque(qp, eta, ThrustTorqueFromInput(qp, eta, U));
  EXPECT_LT((back - U).norm(), 1e-12);
  // Hover at level attitude needs F_total = m g (docs/modelling.md M5).
  EXPECT_NEAR(ThrustTorqueFromInput(qp, Vec3::Zero(), Vec4(9.8, 0, 0, 0)).F_total_N, 19.6, 1e-12);
}
