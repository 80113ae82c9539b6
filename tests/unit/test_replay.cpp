// Recorded vessel motion: the CSV schema with declared units, derived rates, heading unwrap,
// interpolation that never extrapolates, end policies, and refusals naming file, line, column.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "shipland/vessels/motion_stream.hpp"

using namespace shipland::vessels;

namespace {

std::string Csv(const std::string& header, int n, double dt,
                const std::function<std::string(double)>& row) {
  std::ostringstream s;
  s.precision(17);
  s << header << "\n";
  for (int i = 0; i < n; ++i) s << row(i * dt) << "\n";
  return s.str();
}

std::string ErrorOf(const std::string& text, const CsvOptions& o = {}) {
  try {
    ParseMotionCsv(text, "log.csv", o);
  } catch (const StreamError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

const std::string kHeader =
    "t_s,heave_m,heave_rate_mps,heading_rad,yaw_rate_radps,surge_mps,sway_mps";
std::string Row(double t, double z, double psi) {
  std::ostringstream s;
  s.precision(17);
  s << t << "," << z << ",0," << psi << ",0,1,0";
  return s.str();
}

}  // namespace

TEST(MotionCsv, DeclaredUnitsAreConverted) {
  const MotionStream s = ParseMotionCsv(
      "t_s,heave_ft,heading_deg,surge_kn,sway_ftps,heave_rate_ftps,yaw_rate_degps\n"
      "0,1,90,1,1,2,10\n"
      "0.1,2,180,2,2,2,10\n",
      "x.csv");
  ASSERT_EQ(s.samples.size(), 2u);
  EXPECT_DOUBLE_EQ(s.samples[0].z2_m, 0.3048);
  EXPECT_DOUBLE_EQ(s.samples[0].psi2_rad, M_PI / 2);
  EXPECT_DOUBLE_EQ(s.samples[0].u2_mps, 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(s.samples[1].v2_mps, 2 * 0.3048);
  EXPECT_DOUBLE_EQ(s.samples[1].w2_mps, 2 * 0.3048);
  EXPECT_DOUBLE_EQ(s.samples[1].r2_radps, 10 * M_PI / 180);
}

TEST(MotionCsv, MissingRatesAreDerivedAndSaidSo) {
  // z = A sin(w t), psi = 0.1 t: the derived heave rate follows A w cos(w t).
  const double A = 0.5, w = 0.6, dt = 0.01;
  const std::string text =
      Csv("t_s,heave_m,heading_rad,surge_mps,sway_mps", 2001, dt, [&](double t) {
        std::ostringstream r;
        r.precision(17);
        r << t << "," << A * std::sin(w * t) << "," << 0.1 * t << ",1,0";
        return r.str();
      });
  const MotionStream s = ParseMotionCsv(text, "x.csv");
  double worst_rate = 0, worst_acc = 0;
  for (std::size_t i = 10; i + 10 < s.samples.size(); ++i) {
    const double t = s.samples[i].t_s;
    worst_rate = std::max(worst_rate, std::abs(s.samples[i].w2_mps - A * w * std::cos(w * t)));
    worst_acc =
        std::max(worst_acc, std::abs(s.samples[i].heave_acc_mps2 + A * w * w * std::sin(w * t)));
    EXPECT_NEAR(s.samples[i].r2_radps, 0.1, 1e-9);
  }
  // Centred differences and a 50 ms moving average: errors of order (w h)^2 and (w W)^2 / 24.
  EXPECT_LT(worst_rate, 1e-4);
  EXPECT_LT(worst_acc, 1e-4);
  // The four derivations, and the positions dead-reckoned (the log has no x and y).
  ASSERT_EQ(s.notes.size(), 5u);
  EXPECT_NE(s.notes[0].find("heave_rate derived from heave by centred finite differences"),
            std::string::npos);
  EXPECT_NE(s.notes[4].find("x and y dead-reckoned from surge, sway and heading"),
            std::string::npos);
}

TEST(MotionCsv, HeadingIsUnwrappedAcrossPi) {
  const MotionStream s = ParseMotionCsv(
      kHeader + "\n" + Row(0, 0, 3.0) + "\n" + Row(0.1, 0, -3.0) + "\n" + Row(0.2, 0, -2.9) + "\n",
      "x.csv");
  EXPECT_NEAR(s.samples[1].psi2_rad, -3.0 + 2 * M_PI, 1e-15);
  EXPECT_NEAR(s.samples[2].psi2_rad, -2.9 + 2 * M_PI, 1e-15);
  ASSERT_FALSE(s.notes.empty());
  EXPECT_NE(s.notes[0].find("unwrapped"), std::string::npos);
}

TEST(MotionPlayer, ExactAtSamplesAndNeverExtrapolates) {
  MotionStream s = ParseMotionCsv(
      kHeader + "\n" + Row(1.0, 0.1, 0.5) + "\n" + Row(1.5, 0.3, 0.7) + "\n", "x.csv");
  const MotionPlayer lin(s, Interpolation::kLinear, EndPolicy::kStop);
  EXPECT_FALSE(lin.At(0.99).has_value());
  EXPECT_EQ(lin.At(1.0)->z2_m, 0.1);
  EXPECT_EQ(lin.At(1.5)->z2_m, 0.3);
  EXPECT_NEAR(lin.At(1.25)->z2_m, 0.2, 1e-15);
  EXPECT_FALSE(lin.At(1.5000001).has_value());
  const MotionPlayer hold(s, Interpolation::kLinear, EndPolicy::kHold);
  EXPECT_EQ(hold.At(9.0)->z2_m, 0.3);
  EXPECT_EQ(hold.At(9.0)->t_s, 9.0);
  const MotionPlayer loop(s, Interpolation::kLinear, EndPolicy::kLoop);
  EXPECT_NEAR(loop.At(1.75)->z2_m, 0.2, 1e-12);  // 1.75 -> 1.25 in the stream
}

TEST(MotionPlayer, HermiteReproducesACubicWithConsistentRate) {
  // z = t^3 with its exact rate: cubic Hermite reproduces it, and its derivative, exactly.
  std::ostringstream text;
  text.precision(17);
  text << "t_s,heave_m,heave_rate_mps,heading_rad,yaw_rate_radps,surge_mps,sway_mps\n";
  for (int i = 0; i <= 10; ++i) {
    const double t = 0.1 * i;
    text << t << "," << t * t * t << "," << 3 * t * t << "," << t * t << "," << 2 * t << ",0,0\n";
  }
  const MotionPlayer p(ParseMotionCsv(text.str(), "x.csv"), Interpolation::kHermite,
                       EndPolicy::kStop);
  for (double t = 0.0; t <= 1.0; t += 0.013) {
    const auto m = p.At(t);
    ASSERT_TRUE(m.has_value());
    EXPECT_NEAR(m->z2_m, t * t * t, 1e-12) << t;
    EXPECT_NEAR(m->w2_mps, 3 * t * t, 1e-12) << t;
    EXPECT_NEAR(m->psi2_rad, t * t, 1e-12) << t;
    EXPECT_NEAR(m->r2_radps, 2 * t, 1e-12) << t;
  }
  // Linear interpolation of the same stream misses the cubic between samples.
  const MotionPlayer lin(ParseMotionCsv(text.str(), "x.csv"), Interpolation::kLinear,
                         EndPolicy::kStop);
  EXPECT_GT(std::abs(lin.At(0.55)->z2_m - 0.55 * 0.55 * 0.55), 1e-3);
}

TEST(MotionCsv, BadInputNamesFileLineAndColumn) {
  auto expect = [](const std::string& msg, const std::vector<std::string>& parts) {
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << msg << "\n  lacks: " << p;
  };
  const std::string good = kHeader + "\n" + Row(0, 0, 0) + "\n" + Row(0.1, 0, 0) + "\n";
  expect(ErrorOf(""), {"log.csv", "empty"});
  expect(ErrorOf(kHeader + "\n"), {"log.csv", "no data rows"});
  expect(ErrorOf(good + Row(0.05, 0, 0) + "\n"),
         {"log.csv:4: column 1 't_s'", "before the previous row", "increase strictly"});
  expect(ErrorOf(good + Row(0.1, 0, 0) + "\n"), {"log.csv:4: column 1 't_s'", "repeats"});
  expect(ErrorOf(good + "0.2,nan,0,0,0,1,0\n"), {"log.csv:4: column 2 'heave_m'", "finite"});
  expect(ErrorOf(good + "0.2,0,0,inf,0,1,0\n"), {"log.csv:4: column 4 'heading_rad'", "finite"});
  expect(ErrorOf(good + "0.2,0,x,0,0,1,0\n"),
         {"log.csv:4: column 3 'heave_rate_mps'", "'x' is not a number"});
  expect(ErrorOf(good + "0.2,0,0\n"), {"log.csv:4", "3 cells"});
  expect(ErrorOf("t_s,heading_rad,surge_mps,sway_mps\n0,0,0,0\n"),
         {"log.csv:1", "missing required column heave", "heave_m, heave_ft"});
  expect(ErrorOf("t_s,heave_in,heading_rad,surge_mps,sway_mps\n0,0,0,0,0\n"),
         {"log.csv:1: column 2 'heave_in'", "unit 'in' is not declared", "heave_m, heave_ft"});
  expect(ErrorOf("t_s,heave,heading_rad,surge_mps,sway_mps\n0,0,0,0,0\n"),
         {"column 2 'heave'", "unknown column"});
  CsvOptions o;
  o.max_gap_s = 0.5;
  expect(ErrorOf(good + Row(0.7, 0, 0) + "\n", o),
         {"log.csv:4: column 1 't_s'", "gap of 0.6 s", "0.5 s"});
}

// Findings of fuzzing the motion-log parser (tests/fuzz/regressions/motion_csv): values no
// reader accepts are refused with file:line and column, and nothing loops on them.
TEST(MotionCsv, ValuesOutsideTheEnvelopeAreRefusedWithFileLineAndColumn) {
  auto expect = [](const std::string& msg, const std::vector<std::string>& parts) {
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << msg << "\n  lacks: " << p;
  };
  const std::string good = kHeader + "\n" + Row(0, 0, 0) + "\n";
  expect(ErrorOf(good + Row(0.01, 0, 1e12) + "\n"),
         {"log.csv:3: column 4 'heading_rad'", "1000000000000", "at most 10000 rad"});
  expect(ErrorOf(good + Row(0.01, 1e308, 0) + "\n"),
         {"log.csv:3: column 2 'heave_m'", "at most 30 m"});
  expect(ErrorOf(good + Row(0.01, -1e308, 0) + "\n"), {"log.csv:3: column 2 'heave_m'"});
  // A heave that steps by 20 m between two rows 1 ms apart derives a heave rate no reader
  // accepts (400 m/s after the 50 ms average): refused at its row.
  std::string step = "t_s,heave_m,heading_rad,surge_mps,sway_mps\n";
  for (int i = 0; i < 200; ++i) {
    step += std::to_string(i * 0.001) + (i < 100 ? ",0" : ",20") + ",0,1,0\n";
  }
  expect(ErrorOf(step), {"log.csv:", "heave_rate derived here", "at most 100"});
}

TEST(MotionCsv, AHeadingThatWrapsAtEveryRowIsUnwrappedInOnePass) {
  std::string text = "t_s,heave_m,heading_rad,yaw_rate_radps,surge_mps,sway_mps\n";
  for (int i = 0; i < 200000; ++i) {
    text += std::to_string(i * 0.001) + ",0," + (i % 2 ? "3.0" : "-3.0") + ",0,1,0\n";
  }
  const MotionStream s = ParseMotionCsv(text, "wraps.csv");
  ASSERT_EQ(s.samples.size(), 200000u);
  for (const auto& m : s.samples) ASSERT_LT(std::abs(m.psi2_rad), 4.0);
  EXPECT_NE(s.notes.front().find("unwrapped across +-pi at 199999 row(s)"), std::string::npos)
      << s.notes.front();
}
