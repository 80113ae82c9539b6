// trajectory.csv: one row per control step, SI units and radians. The same schema comes out of
// `shipland sim` and of a distributed run's recording.
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "shipland/sim/simulator.hpp"

namespace shipland::io {

// One row, column by column in file order.
struct TrajectoryRow {
  static constexpr int kColumns = 66;
  std::array<double, kColumns> v{};
};

// The header names, in file order.
const std::array<const char*, TrajectoryRow::kColumns>& TrajectoryColumns();

TrajectoryRow RowFromRecord(const sim::StepRecord& r);

// Buffered writer; doubles are written in their shortest form that reads back exactly
// (libfmt's Dragonbox, into a 4 MiB buffer written out when a row might not fit).
class TrajectoryCsvWriter {
 public:
  explicit TrajectoryCsvWriter(const std::string& path);  // throws std::runtime_error
  ~TrajectoryCsvWriter();
  TrajectoryCsvWriter(const TrajectoryCsvWriter&) = delete;
  TrajectoryCsvWriter& operator=(const TrajectoryCsvWriter&) = delete;

  void Write(const TrajectoryRow& row);
  void Close();  // throws if the data could not all be written

 private:
  void Flush();
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
};

}  // namespace shipland::io
