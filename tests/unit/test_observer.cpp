// The disturbance observer (13): exact exponential convergence for a constant D, and the
// error bound that (15) implies for a slowly varying D.
#include <gtest/gtest.h>

#include <cmath>

#include "shipland/core/observer.hpp"

using namespace shipland::core;

namespace {
// A relative state whose e2 follows de2/dt = f + U0 + D exactly, with f + U0 held per step.
RelativeState WithE2(const Vec4& e2, const Vec4& f) {
  RelativeState r;
  r.e2 = e2;
  r.f = f;
  return r;
}
}  // namespace

class ObserverConstantD : public ::testing::TestWithParam<double> {};

TEST_P(ObserverConstantD, ErrorDecaysExactlyAsExpMinusLt) {
  const double dt = GetParam();
  ObserverParams p;
  p.L = Vec4(0.3, 0.5, 1.0, 2.0);
  DisturbanceObserver obs(p);
  const Vec4 D(0.7, -1.2, 0.05, 3.0);
  const Vec4 f(-9.8, 0.1, -0.2, 0.3);
  const Vec4 U0(9.5, -0.4, 0.2, 1.0);
  Vec4 e2(0.1, 0.2, -0.3, 0.4);
  obs.Reset(WithE2(e2, f));
  ASSERT_LT(obs.Dhat().norm(), 1e-15);  // z(0) = -L e2(0) gives D_hat(0) = 0
  const Vec4 err0 = D - obs.Dhat();
  for (int k = 1; k <= 200; ++k) {
    e2 += (f + U0 + D) * dt;  // exact for constant right-hand side
    obs.Update(WithE2(e2, f), U0, dt);
    const double t = k * dt;
    for (int i = 0; i < 4; ++i) {
      const double expected = err0[i] * std::exp(-p.L[i] * t);
      EXPECT_NEAR(D[i] - obs.Dhat()[i], expected, 1e-9 * std::abs(err0[i]) + 1e-12)
          << "dt " << dt << " step " << k << " channel " << i;
    }
    // (13): D_hat = z + L e2
    EXPECT_LT((obs.z() + p.L.cwiseProduct(e2) - obs.Dhat()).norm(), 1e-12);
  }
}

// Exactness holds for any positive dt, small or large against 1/L.
INSTANTIATE_TEST_SUITE_P(Steps, ObserverConstantD, ::testing::Values(0.001, 0.05, 0.7));

TEST(Observer, SlowlyVaryingDisturbanceStaysInsideBoundOf15) {
  ObserverParams p;
  p.L = Vec4::Constant(0.3);  // the paper's
  DisturbanceObserver obs(p);
  const double A = 0.5, w = 0.02, dt = 0.001;  // D = A sin(w t): |dD/dt| <= eps = A w
  const double eps = A * w;
  const Vec4 f = Vec4::Constant(0.2), U0 = Vec4::Constant(-0.1);
  // e2(t) = (f + U0) t + A (1 - cos w t) / w, so de2/dt = f + U0 + D exactly.
  auto e2_at = [&](double t) {
    return Vec4((f + U0) * t + Vec4::Constant(A * (1 - std::cos(w * t)) / w));
  };
  obs.Reset(WithE2(e2_at(0), f));
  const Vec4 err0 = Vec4::Constant(0.0) - obs.Dhat();
  // From (15), discretised: |err_k| <= a |err_{k-1}| + eps dt (a + (1 - a) / 2), a = exp(-l dt),
  // which tends to |err_0| e^{-l t} + (eps / l)(1 - e^{-l t}) as dt -> 0.
  const double l = p.L[0], a = std::exp(-l * dt);
  double bound = std::abs(err0[0]);
  double worst_ratio = 0.0, largest_error = 0.0;
  for (int k = 1; k <= 300000; ++k) {
    const double t = k * dt;
    obs.Update(WithE2(e2_at(t), f), U0, dt);
    bound = a * bound + eps * dt * (a + (1 - a) / 2);
    const double err = std::abs(A * std::sin(w * t) - obs.Dhat()[0]);
    worst_ratio = std::max(worst_ratio, err / bound);
    if (t > 50.0) largest_error = std::max(largest_error, err);
  }
  EXPECT_LE(worst_ratio, 1.0);
  // The bound is tight for a slow sinusoid (the error tends to dD/dt / l): the check is not
  // vacuous.
  EXPECT_GT(largest_error, 0.8 * eps / l);
  EXPECT_LT(largest_error, 1.01 * eps / l);
}

// The split (docs/modelling.md M12): the prediction made once step k-1 is known, completed with
// e2 of step k, equals the one-piece solution of the header's formula to rounding, over a run
// of random steps; and Update is that prediction completed, bit for bit.
TEST(Observer, TheSplitEqualsTheOnePieceUpdateToRounding) {
  ObserverParams p;
  p.L = Vec4(0.3, 0.5, 1.0, 2.0);
  DisturbanceObserver split(p), whole(p);
  std::srand(7);
  auto noise = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  const double dt = 0.001;
  Vec4 e2(0.1, 0.2, -0.3, 0.4), f(-9.8, 0.1, -0.2, 0.3);
  split.Reset(WithE2(e2, f));
  whole.Reset(WithE2(e2, f));
  Vec4 Dhat = Vec4::Zero(), e2_prev = e2, f_prev = f;
  double worst = 0.0;
  for (int k = 1; k <= 5000; ++k) {
    const Vec4 U0(9.8 + noise(), noise(), noise(), noise());
    const ObserverPrediction pred = split.Predict(U0, dt);
    e2 += dt * Vec4(noise(), noise(), noise(), noise()) * 5.0;
    f = Vec4(-9.8 + 0.1 * noise(), 0.1 * noise(), 0.1 * noise(), 0.1 * noise());
    const Vec4 completed = pred.Complete(e2);
    split.Complete(WithE2(e2, f), pred);
    ASSERT_TRUE(completed == split.Dhat()) << "step " << k;
    ASSERT_TRUE(whole.Update(WithE2(e2, f), U0, dt) == split.Dhat()) << "step " << k;
    // The header's one-piece formula, written out.
    const Vec4 a = (-p.L * dt).array().exp().matrix();
    Dhat =
        a.cwiseProduct(Dhat) + (Vec4::Ones() - a).cwiseProduct((e2 - e2_prev) / dt - f_prev - U0);
    e2_prev = e2;
    f_prev = f;
    worst = std::max(worst, (split.Dhat() - Dhat).cwiseAbs().maxCoeff() /
                                std::max(1.0, Dhat.cwiseAbs().maxCoeff()));
  }
  EXPECT_LT(worst, 1e-12) << "largest difference, relative to |D_hat| (or 1)";
  EXPECT_GT(Dhat.cwiseAbs().maxCoeff(), 0.01) << "the run moved the estimate";
}
