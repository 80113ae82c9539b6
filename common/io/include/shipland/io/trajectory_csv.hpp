// trajectory.csv: one row per control step, SI units and radians. The same schema comes out of
// `shipland sim` and of a distributed run's recording.
#pragma once

#include <array>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "shipland/sim/simulator.hpp"

namespace shipland::io {

// One row, column by column in file order.
struct TrajectoryRow {
  static constexpr int kColumns = 78;
  std::array<double, kColumns> v{};
};

// The header names, in file order.
const std::array<const char*, TrajectoryRow::kColumns>& TrajectoryColumns();

TrajectoryRow RowFromRecord(const sim::StepRecord& r);

// Buffered writer; doubles are written in their shortest form that reads back exactly
// (libfmt's Dragonbox). Rows are formatted and written on a thread of the writer's own, in
// batches, so that a caller producing rows (the simulator) runs beside the formatting; the
// file holds the rows in the order given. A failure to write is thrown by the next Write or by
// Close.
class TrajectoryCsvWriter {
 public:
  explicit TrajectoryCsvWriter(const std::string& path);  // throws std::runtime_error
  ~TrajectoryCsvWriter();
  TrajectoryCsvWriter(const TrajectoryCsvWriter&) = delete;
  TrajectoryCsvWriter& operator=(const TrajectoryCsvWriter&) = delete;

  void Write(const TrajectoryRow& row);
  void Close();  // throws if the data could not all be written

 private:
  struct Worker;
  void Hand();  // the batch to the worker
  std::string path_;
  std::vector<TrajectoryRow> batch_;
  std::unique_ptr<Worker> worker_;
};

}  // namespace shipland::io
