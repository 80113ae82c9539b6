// The paper's Section IV scenario closes the loop (Theorem 1's claims, Figs. 2-5).
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#include "shipland/config/scenario_config.hpp"
#include "shipland/io/csv_table.hpp"
#include "shipland/io/trajectory_csv.hpp"
#include "shipland/sim/simulator.hpp"
#include "shipland/sim/summary.hpp"

using namespace shipland;

namespace {
sim::Scenario Paper() {
  return config::LoadScenarioFile(std::string(SHIPLAND_SOURCE_DIR) + "/configs/paper.yaml")
      .scenario;
}
}  // namespace

TEST(ClosedLoop, PaperScenarioLands) {
  const sim::Scenario s = Paper();
  sim::Simulator simulator(s);
  sim::SummaryOptions opt;
  opt.horizon_s = s.sim.horizon_s;
  sim::SummaryAccumulator acc(opt);
  core::Vec4 max_err_late = core::Vec4::Zero();
  core::Vec4 max_e1_late = core::Vec4::Zero();
  std::int64_t outside = 0;
  for (;;) {
    const sim::StepRecord& r = simulator.record();
    acc.Add(r);
    // U stays inside its bounds at every step.
    for (int i = 0; i < 4; ++i) {
      if (r.control.U[i] < s.controller.bounds.lower[i] ||
          r.control.U[i] > s.controller.bounds.upper[i]) {
        ++outside;
      }
    }
    if (r.t_s >= 10.0) {
      max_err_late = max_err_late.cwiseMax((r.D - r.Dhat).cwiseAbs());
      max_e1_late = max_e1_late.cwiseMax(r.rel.e1.cwiseAbs());
    }
    if (simulator.Done()) break;
    simulator.Advance();
  }
  EXPECT_EQ(outside, 0);
  const sim::Summary sum = acc.Result();
  ASSERT_TRUE(sum.finite);
  EXPECT_EQ(sum.steps, 60001);
  // e1 starts at [0.5 m, -9.7 deg, 9.7 deg, -2 rad] ...
  EXPECT_GT(sum.e1_max_abs[0], 0.49);
  EXPECT_GT(sum.e1_max_abs[3], 1.99);
  // ... and after 10 s stays in a small neighbourhood of zero: a few cm, a fraction of a degree
  // (the noise zeta keeps it from reaching zero exactly).
  EXPECT_LT(max_e1_late[0], 0.03);
  EXPECT_LT(max_e1_late[1], 0.01);
  EXPECT_LT(max_e1_late[2], 0.01);
  EXPECT_LT(max_e1_late[3], 0.01);
  ASSERT_TRUE(sum.z_settle_time_s.has_value());
  EXPECT_LT(*sum.z_settle_time_s, 10.0);
  // Saturation is real in the transient (U4, the yaw channel, starts at its bound) ...
  EXPECT_GT(sum.saturated_fraction_per_input[3], 0.0);
  // ... and D - D_hat stays bounded after the transient: of the order of the noise
  // (zeta has standard deviation 0.1, i.e. 0.05 m/s^2 in channel 1, 0.08 rad/s^2 in 2-3).
  for (int i = 0; i < 4; ++i) EXPECT_LT(max_err_late[i], 1.0) << "channel " << i;
}

TEST(ClosedLoop, SameSeedIsBitIdenticalAndSeedMatters) {
  auto run = [](const sim::Scenario& s) {
    sim::Simulator simulator(s);
    std::vector<io::TrajectoryRow> rows;
    for (;;) {
      rows.push_back(io::RowFromRecord(simulator.record()));
      if (simulator.Done()) break;
      simulator.Advance();
    }
    return rows;
  };
  sim::Scenario s = Paper();
  s.sim.horizon_s = 5.0;
  const auto a = run(s);
  const auto b = run(s);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(io::TrajectoryRow)), 0);
  s.sim.seed = 2;
  const auto c = run(s);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(io::TrajectoryRow)), 0);
}

TEST(ClosedLoop, ResetRestartsTheSameRun) {
  sim::Scenario s = Paper();
  s.sim.horizon_s = 1.0;
  sim::Simulator simulator(s);
  while (!simulator.Done()) simulator.Advance();
  const io::TrajectoryRow first_end = io::RowFromRecord(simulator.record());
  simulator.Reset();
  EXPECT_EQ(simulator.record().k, 0);
  while (!simulator.Done()) simulator.Advance();
  const io::TrajectoryRow again = io::RowFromRecord(simulator.record());
  // Bit for bit, the columns without a value (nan: no deck forecast) included.
  EXPECT_EQ(std::memcmp(again.v.data(), first_end.v.data(), sizeof(again.v)), 0);
}

// trajectory.csv is formatted on a thread of the writer's own, in batches: every row comes back
// in the order written, each value bit for bit (shortest round-trip form), over several batches
// and a part batch at the end.
TEST(TrajectoryCsv, RowsComeBackInOrderAndExactAcrossBatches) {
  const std::string path = ::testing::TempDir() + "/trajectory_csv_rows.csv";
  std::vector<io::TrajectoryRow> rows(5000 + 123);
  std::uint64_t bits = 0x9e3779b97f4a7c15ull;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (int c = 0; c < io::TrajectoryRow::kColumns; ++c) {
      bits ^= bits << 13, bits ^= bits >> 7, bits ^= bits << 17;
      double v = 0.0;
      std::uint64_t b =
          (bits & 0x800fffffffffffffull) | (std::uint64_t{0x3f0 + (bits >> 56) % 32} << 52);
      std::memcpy(&v, &b, sizeof v);
      rows[i].v[static_cast<std::size_t>(c)] = c == 0 ? static_cast<double>(i) : v;
    }
  }
  rows[7].v[3] = 5e-324;  // the smallest subnormal
  rows[8].v[4] = -1.7976931348623157e308;
  {
    io::TrajectoryCsvWriter w(path);
    for (const auto& r : rows) w.Write(r);
    w.Close();
  }
  const io::CsvTable t = io::ReadCsvTable(path);
  ASSERT_EQ(t.rows.size(), rows.size());
  ASSERT_EQ(t.header.size(), static_cast<std::size_t>(io::TrajectoryRow::kColumns));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (int c = 0; c < io::TrajectoryRow::kColumns; ++c) {
      const double want = rows[i].v[static_cast<std::size_t>(c)];
      ASSERT_EQ(std::memcmp(&t.rows[i][static_cast<std::size_t>(c)], &want, sizeof want), 0)
          << "row " << i << " column " << c;
    }
  }
}

// A write that fails (a full device) is not lost on the formatting thread: Close() throws,
// naming the file.
TEST(TrajectoryCsv, AFailedWriteIsThrownByClose) {
  io::TrajectoryCsvWriter w("/dev/full");
  io::TrajectoryRow r;
  r.v.fill(1.0 / 3.0);
  bool thrown = false;
  try {
    for (int i = 0; i < 20000; ++i) w.Write(r);  // past the 4 MiB buffer
    w.Close();
  } catch (const std::runtime_error& e) {
    thrown = true;
    EXPECT_NE(std::string(e.what()).find("/dev/full: write failed"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(thrown);
}
