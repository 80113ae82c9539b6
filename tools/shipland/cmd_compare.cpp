// `shipland compare`: two trajectory.csv files column by column.
#include <spdlog/spdlog.h>

#include <cmath>

#include "commands.hpp"
#include "shipland/io/csv_table.hpp"

namespace shipland::tools {

namespace {

struct CompareOptions {
  std::string a, b;
  double tolerance = 1e-9;
  std::vector<std::string> columns;  // empty: every column of a
};

int RunCompare(const CompareOptions& o) {
  io::CsvTable a, b;
  try {
    a = io::ReadCsvTable(o.a);
    b = io::ReadCsvTable(o.b);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  if (a.rows.size() != b.rows.size()) {
    spdlog::error("{} has {} rows, {} has {}", o.a, a.rows.size(), o.b, b.rows.size());
    return 1;
  }
  const std::vector<std::string>& names = o.columns.empty() ? a.header : o.columns;
  int bad = 0;
  for (const auto& name : names) {
    std::size_t ia = 0, ib = 0;
    try {
      ia = a.Column(name);
      ib = b.Column(name);
    } catch (const std::out_of_range&) {
      spdlog::error("column '{}' is missing from one of the files", name);
      return 2;
    }
    double worst = 0.0;
    std::size_t at = 0;
    for (std::size_t r = 0; r < a.rows.size(); ++r) {
      const double x = a.rows[r][ia], y = b.rows[r][ib];
      // Both without a value (nan: trajectory.csv's fc_* before a forecast) agree; one alone
      // differs without bound.
      const bool both_nan = std::isnan(x) && std::isnan(y);
      const double d = both_nan ? 0.0 : std::isnan(x) || std::isnan(y) ? HUGE_VAL : std::abs(x - y);
      if (!(d <= worst)) {  // also catches NaN
        worst = d;
        at = r;
      }
    }
    const bool ok = worst <= o.tolerance;
    if (!ok) ++bad;
    if (!ok || spdlog::get_level() <= spdlog::level::debug) {
      spdlog::log(ok ? spdlog::level::debug : spdlog::level::err,
                  "{}: max |difference| {:.3g} at row {} (t = {})", name, worst, at + 1,
                  a.rows[at][0]);
    }
  }
  if (bad > 0) {
    spdlog::error("{} of {} columns differ by more than {}", bad, names.size(), o.tolerance);
    return 1;
  }
  spdlog::info("{} rows, {} columns: equal to within {}", a.rows.size(), names.size(), o.tolerance);
  return 0;
}

}  // namespace

Action AddCompareCommand(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* sub = app.add_subcommand(
      "compare", "Compare two trajectory.csv files column by column; exit 1 if any differs");
  sub->add_option("a", o->a, "first CSV")->required()->check(CLI::ExistingFile);
  sub->add_option("b", o->b, "second CSV")->required()->check(CLI::ExistingFile);
  sub->add_option("--tolerance", o->tolerance, "largest allowed absolute difference")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--columns", o->columns, "only these columns");
  return [o] { return RunCompare(*o); };
}

}  // namespace shipland::tools
