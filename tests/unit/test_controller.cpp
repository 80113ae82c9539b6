// Saturation (10) with the asymmetric bounds of Section IV, and the backstepping law.
#include <gtest/gtest.h>

#include "shipland/core/controller.hpp"

using namespace shipland::core;

TEST(Saturation, PaperBoundsClipEachSideSeparately) {
  const SaturationBounds b;  // U1 in [0, 10], U2, U3 in [-2, 6], U4 in [-6, 6]
  std::uint8_t mask = 0xff;
  EXPECT_EQ(Saturate(Vec4(5, 1, -1, 0), b, &mask), Vec4(5, 1, -1, 0));
  EXPECT_EQ(mask, 0);
  EXPECT_EQ(Saturate(Vec4(-1, -3, 7, -7), b, &mask), Vec4(0, -2, 6, -6));
  EXPECT_EQ(mask, 0b1111);
  EXPECT_EQ(Saturate(Vec4(12, 5.9, -2.5, 6.5), b, &mask), Vec4(10, 5.9, -2, 6));
  EXPECT_EQ(mask, 0b1101);
  // Asymmetry: -3 clips to -2 on U2 but passes on U4; 5 passes on U2 and U4.
  EXPECT_EQ(Saturate(Vec4(3, -3, 5, -3), b, &mask), Vec4(3, -2, 5, -3));
  EXPECT_EQ(mask, 0b0010);
  // The bounds themselves are inside.
  EXPECT_EQ(Saturate(b.lower, b, &mask), b.lower);
  EXPECT_EQ(mask, 0);
  EXPECT_EQ(Saturate(b.upper, b, &mask), b.upper);
  EXPECT_EQ(mask, 0);
}

TEST(Controller, CancelsModelAndDisturbanceAtEquilibrium) {
  // At e1 = e1d, e2 = 0 with a level quadrotor, (26) reduces to U0 = -f - D_hat.
  ControllerParams p;
  BacksteppingController c(p);
  RelativeState rel;
  rel.f = Vec4(-9.8, 0.01, -0.02, 0.03);
  const Vec4 Dhat(0.1, 0.2, 0.3, 0.4);
  const ControlOutput out = c.Compute(rel, Dhat, Reference{});
  EXPECT_LT((out.U0 - (-rel.f - Dhat)).norm(), 1e-15);
  EXPECT_EQ(out.U, out.U0);
  EXPECT_EQ(out.saturated_mask, 0);
}

TEST(Controller, BacksteppingTermsMatchEquations) {
  // With R = I and no reference motion: alpha = -k1 z1 (22), z2 = e2 - alpha (17),
  // alpha_dot = -k1 e1_dot (27), U0 = -k2 z2 - z1 + alpha_dot - f - D_hat (26).
  ControllerParams p;
  p.bounds.lower = Vec4::Constant(-1e9);
  p.bounds.upper = Vec4::Constant(1e9);
  BacksteppingController c(p);
  RelativeState rel;
  rel.e1 = Vec4(0.5, -0.1, 0.1, -2.0);
  rel.e2 = Vec4(0.1, 0.1, 0.1, 0.1);
  rel.e1_dot = rel.e2;
  const Vec4 z1 = rel.e1;
  const Vec4 alpha = -p.k1.cwiseProduct(z1);
  const Vec4 z2 = rel.e2 - alpha;
  const Vec4 U0 = -p.k2.cwiseProduct(z2) - z1 - p.k1.cwiseProduct(rel.e1_dot) - rel.f;
  const ControlOutput out = c.Compute(rel, Vec4::Zero(), Reference{});
  EXPECT_LT((out.alpha - alpha).norm(), 1e-15);
  EXPECT_LT((out.z2 - z2).norm(), 1e-15);
  EXPECT_LT((out.U0 - U0).norm(), 1e-14);
}
