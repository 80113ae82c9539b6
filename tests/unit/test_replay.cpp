// Recorded vessel motion: the CSV schema with declared units, derived rates, heading unwrap,
// interpolation that never extrapolates, end policies, and refusals naming file, line, column.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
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

// Deck roll and pitch columns with units; rates derived where absent; level without them.
TEST(MotionCsv, TheDecksRollAndPitchAreReadAndTheirRatesDerived) {
  const double A = 2.0, w = 0.5, dt = 0.02;  // roll 2 deg at 0.5 rad/s
  const std::string text =
      Csv("t_s,heave_m,heading_rad,surge_mps,sway_mps,x_m,y_m,roll_deg,pitch_rad,pitch_rate_radps",
          1001, dt, [&](double t) {
            std::ostringstream r;
            r.precision(17);
            r << t << ",0,0,1,0," << t << ",0," << A * std::sin(w * t) << ",0.01,0.25";
            return r.str();
          });
  const MotionStream s = ParseMotionCsv(text, "deck.csv");
  const double deg = M_PI / 180.0;
  for (std::size_t i = 10; i + 10 < s.samples.size(); ++i) {
    const MotionSample& m = s.samples[i];
    EXPECT_NEAR(m.roll_rad, A * deg * std::sin(w * m.t_s), 1e-12);
    EXPECT_NEAR(m.roll_rate_radps, A * deg * w * std::cos(w * m.t_s), 1e-5);
    EXPECT_DOUBLE_EQ(m.pitch_rad, 0.01);
    EXPECT_DOUBLE_EQ(m.pitch_rate_radps, 0.25);  // given: not derived
  }
  bool said = false;
  for (const auto& n : s.notes) said = said || n.find("roll_rate derived from roll") == 0;
  EXPECT_TRUE(said);
  // A rate without its angle is refused, naming both.
  EXPECT_NE(ErrorOf("t_s,heave_m,heading_rad,surge_mps,sway_mps,x_m,y_m,roll_rate_degps\n"
                    "0,0,0,1,0,0,0,1\n0.1,0,0,1,0,0,0,1\n")
                .find("roll_rate without roll"),
            std::string::npos);
  // Angles beyond a quarter turn are outside the envelope.
  EXPECT_NE(ErrorOf("t_s,heave_m,heading_rad,surge_mps,sway_mps,roll_deg\n0,0,0,1,0,95\n")
                .find("roll_deg"),
            std::string::npos);
}

// A log without positions: dead-reckoned from surge, sway and heading (here a turn at a
// constant rate, whose track is a circle of radius u / r); one of x and y alone is refused.
TEST(MotionCsv, ALogWithoutPositionsIsDeadReckoned) {
  const double u = 5.0, r = 0.05, dt = 0.02;
  const MotionStream s =
      ParseMotionCsv(Csv("t_s,heave_m,heading_rad,yaw_rate_radps,surge_mps,sway_mps", 3001, dt,
                         [&](double t) {
                           std::ostringstream row;
                           row.precision(17);
                           row << t << ",0," << r * t << "," << r << "," << u << ",0";
                           return row.str();
                         }),
                     "turn.csv");
  const double R = u / r;
  for (const MotionSample& m : s.samples) {
    // x = R sin(r t), y = R (1 - cos(r t)); the trapezoidal rule errs by O(dt^2).
    EXPECT_NEAR(m.x2_m, R * std::sin(r * m.t_s), 1e-3);
    EXPECT_NEAR(m.y2_m, R * (1.0 - std::cos(r * m.t_s)), 1e-3);
  }
  EXPECT_NE(s.notes.back().find("x and y dead-reckoned from surge, sway and heading"),
            std::string::npos);
  EXPECT_NE(ErrorOf("t_s,heave_m,heading_rad,surge_mps,sway_mps,x_m\n0,0,0,1,0,0\n")
                .find("column x without y"),
            std::string::npos);
  // Beyond the envelope (10 km): refused at its row, saying what to do.
  const std::string far =
      ErrorOf(Csv("t_s,heave_m,heading_rad,surge_mps,sway_mps", 300, 1.0, [](double t) {
        std::ostringstream row;
        row << t << ",0,0,50,0";
        return row.str();
      }));
  EXPECT_NE(far.find("the position dead-reckoned here is"), std::string::npos) << far;
  EXPECT_NE(far.find("vessel.source.end_s"), std::string::npos) << far;
}

// The smoother: zero phase (a wave passes without delay, nearly whole), the noise above its
// cutoff taken out, everything but the deck untouched.
TEST(MotionStream, SmoothedIsZeroPhaseAndTakesTheNoiseOut) {
  MotionStream s;
  s.source = "noisy";
  const double w = 0.8, dt = 0.02;
  std::uint64_t x = 12345;
  auto noise = [&x] {  // a small LCG: uniform in [-0.5, 0.5) (RMS 0.29)
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(x >> 11) / 9007199254740992.0 - 0.5;
  };
  for (int i = 0; i < 20000; ++i) {
    MotionSample m;
    m.t_s = i * dt;
    m.z2_m = std::sin(w * m.t_s) + 0.1 * noise();
    m.psi2_rad = 0.001 * i;
    s.samples.push_back(m);
  }
  const MotionStream f = Smoothed(s, 0.5);
  double worst = 0.0, sq = 0.0;
  int n = 0;
  for (std::size_t i = 2000; i + 2000 < f.samples.size(); ++i) {
    const double t = f.samples[i].t_s;
    // |H|^2 at 0.8 rad/s (0.127 Hz) for a 0.5 Hz cutoff: 0.9963; no delay.
    const double err = f.samples[i].z2_m - 0.99632 * std::sin(w * t);
    worst = std::max(worst, std::abs(err));
    sq += err * err;
    ++n;
    EXPECT_DOUBLE_EQ(f.samples[i].psi2_rad, s.samples[i].psi2_rad);
  }
  // The noise: 0.029 m RMS white over 25 Hz, 0.5 Hz of it kept: about 0.0058 m.
  EXPECT_LT(std::sqrt(sq / n), 0.008);
  EXPECT_LT(worst, 0.03);
  EXPECT_NE(f.notes.back().find("low-passed at 0.5 Hz"), std::string::npos);
}

// Held: the newest sample at or before a time, as it is (no interpolation), with the end
// policies.
TEST(MotionPlayer, HeldGivesTheSamplesAsTheyWere) {
  MotionStream s;
  s.source = "h";
  for (int i = 0; i < 5; ++i) {
    MotionSample m;
    m.t_s = i * 0.1;
    m.z2_m = i;
    s.samples.push_back(m);
  }
  const MotionPlayer stop(s, Interpolation::kHermite, EndPolicy::kStop);
  EXPECT_FALSE(stop.Held(-0.01));
  EXPECT_DOUBLE_EQ(stop.Held(0.0)->z2_m, 0.0);
  EXPECT_DOUBLE_EQ(stop.Held(0.19)->z2_m, 1.0);
  EXPECT_DOUBLE_EQ(stop.Held(0.19)->t_s, 0.1);
  EXPECT_DOUBLE_EQ(stop.Held(0.4)->z2_m, 4.0);
  EXPECT_FALSE(stop.Held(0.41));
  const MotionPlayer hold(s, Interpolation::kHermite, EndPolicy::kHold);
  EXPECT_DOUBLE_EQ(hold.Held(7.0)->z2_m, 4.0);
  const MotionPlayer loop(s, Interpolation::kHermite, EndPolicy::kLoop);
  EXPECT_DOUBLE_EQ(loop.Held(0.45)->z2_m, 0.0);  // 0.05 into the second pass
}
