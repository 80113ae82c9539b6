// R_r1 of (2), its inverse R_r12 and d(R_r1^-1)/dt; the 4x4 R of (19).
#include <gtest/gtest.h>

#include "shipland/core/plant.hpp"
#include "shipland/core/quadrotor.hpp"
#include "shipland/core/relative_model.hpp"

using namespace shipland::core;

TEST(Kinematics, EulerRateMatrixTimesInverseIsIdentity) {
  for (double phi = -1.4; phi <= 1.4; phi += 0.2) {
    for (double theta = -1.4; theta <= 1.4; theta += 0.2) {
      const Vec3 eta(phi, theta, 0.7);
      const Mat3 product = EulerRateMatrix(eta) * EulerRateMatrixInverse(eta);
      EXPECT_LT((product - Mat3::Identity()).norm(), 1e-12) << "phi " << phi << " theta " << theta;
    }
  }
}

TEST(Kinematics, RelativeRTimesInverseIsIdentity) {
  QuadrotorState x;
  x.eta_rad = Vec3(-0.3, 0.4, 1.0);
  const RelativeState rel = ComputeRelative(QuadrotorParams{}, x, VesselKinematics{});
  EXPECT_LT((rel.R * rel.R_inv - Mat4::Identity()).norm(), 1e-12);
  EXPECT_LT((rel.R_inv * rel.R - Mat4::Identity()).norm(), 1e-12);
}

TEST(Kinematics, AltitudeRowIsLastRowOfRotation) {
  const Vec3 eta(0.3, -0.2, 2.1);
  EXPECT_LT((BodyToEarth(eta).row(2) - AltitudeRow(eta)).norm(), 1e-15);
  const Mat3 R = BodyToEarth(eta);
  EXPECT_LT((R * R.transpose() - Mat3::Identity()).norm(), 1e-12);
}

// Along a real trajectory of the plant (tumbling, so every term of the derivative is exercised),
// d(R_r1^-1)/dt from the model equals a central finite difference of R_r1^-1.
TEST(Kinematics, InverseDerivativeMatchesFiniteDifference) {
  QuadrotorDisturbanceParams dist;
  dist.noise_variance = 0.0;
  QuadrotorPlant plant(QuadrotorParams{}, dist, 1, 7);
  QuadrotorState x0;
  x0.eta_rad = Vec3(0.2, -0.3, 0.1);
  x0.Omega_B_radps = Vec3(0.8, -0.6, 0.5);
  plant.Reset(x0);
  QuadrotorInput in;
  in.F_total_N = 20.0;
  in.M_B_Nm = Vec3(0.3, -0.2, 0.1);
  const double h = 1e-4;
  std::vector<QuadrotorState> traj;
  for (int k = 0; k < 3000; ++k) {
    traj.push_back(plant.state());
    plant.Step(k * h, h, in);
  }
  double worst = 0.0;
  for (std::size_t k = 1; k + 1 < traj.size(); k += 50) {
    const Mat3 fd = (EulerRateMatrixInverse(traj[k + 1].eta_rad) -
                     EulerRateMatrixInverse(traj[k - 1].eta_rad)) /
                    (2 * h);
    const Vec3 eta_dot = EulerRateMatrix(traj[k].eta_rad) * traj[k].Omega_B_radps;
    const Mat3 model = EulerRateMatrixInverseDot(traj[k].eta_rad, eta_dot);
    ASSERT_GT(model.norm(), 0.1);  // the check is not trivially about zeros
    worst = std::max(worst, (fd - model).norm());
  }
  EXPECT_LT(worst, 1e-6);
}
