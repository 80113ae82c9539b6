// A numeric CSV file read whole: a header row and rows of doubles.
#pragma once

#include <string>
#include <vector>

namespace shipland::io {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  // Index of a column by name; throws std::out_of_range naming it if absent.
  std::size_t Column(const std::string& name) const;
};

// Throws std::runtime_error naming the file and line of anything unreadable.
CsvTable ReadCsvTable(const std::string& path);

}  // namespace shipland::io
