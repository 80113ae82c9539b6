// The recording's tables, each described once: its columns, from which the recorder makes the
// table and its INSERT, and the reader its SELECT. The per-step tables are the stamp, then one
// column per field of the type's codec (recording/codecs.hpp), then refused_as.
#pragma once

#include <string>
#include <vector>

#include "shipland/recording/codecs.hpp"

namespace shipland::recording {

struct Column {
  std::string name;
  std::string type;  // INTEGER, REAL or TEXT, with any constraint ("TEXT PRIMARY KEY")
};

struct TableSchema {
  std::string name;
  std::vector<Column> columns;
  std::string Create() const;  // CREATE TABLE name(column type, ...)
  std::string Insert() const;  // INSERT INTO name VALUES(?, ...): bind 1.. in column order
  // SELECT the columns, in order, FROM name, then tail (" ORDER BY ...").
  std::string Select(const std::string& tail = "") const;
  // The position of a column in Select's result (and Insert's bind index less one).
  int Index(const std::string& column) const;
};

const TableSchema& MetaTable();
const TableSchema& TopicsTable();
const TableSchema& ComponentStatusTable();
const TableSchema& RefusedTable();
const TableSchema& FaultEventTable();

// The columns every per-step table begins with: seq, sim_time_s, publish_system_ns,
// publish_steady_ns, receive_system_ns, receive_steady_ns.
const std::vector<Column>& StampColumns();
inline constexpr int kStampColumns = 6;
// A per-step table: the stamp, the codec's fields (REAL), refused_as (TEXT, NULL unless the
// consumers refused the sample).
template <typename T>
TableSchema StepTable(const Codec<T>& codec) {
  TableSchema t{codec.table, StampColumns()};
  for (const auto& f : codec.fields) t.columns.push_back({f.name, "REAL"});
  t.columns.push_back({"refused_as", "TEXT"});
  return t;
}

}  // namespace shipland::recording
