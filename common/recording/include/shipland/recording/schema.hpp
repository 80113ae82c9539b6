// The recording's tables, each described once: its columns, from which the recorder makes the
// table and its INSERT, and the reader its SELECT. The per-step tables are the stamp, then one
// column per field of the type's codec (recording/codecs.hpp), then refused_as.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shipland/recording/codecs.hpp"

namespace shipland::recording {

class Database;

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
// The plant's touchdown (Touchdown samples), one row each.
const TableSchema& TouchdownTable();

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

// The per-step tables the schema knows (whatever a file's `topics` says), and whether a table
// is one of them, or of the tables every recording has.
const std::vector<std::string>& StepTableNames();
bool IsStepTable(const std::string& table);
bool IsKnownTable(const std::string& table);
// Whether a recording has a table, a table a column (an older shipland's may lack some).
bool HasTable(Database& db, const std::string& name);
bool HasColumn(Database& db, const std::string& table, const std::string& column);
// No run has a step beyond this (sim::kMaxControlSteps is far below): a larger seq in a file is
// not a step, and arithmetic on it cannot overflow.
inline constexpr std::int64_t kMaxSeq = std::int64_t{1} << 62;

// The field columns of a per-step table, by the codec of its type.
std::vector<std::string> StepFieldNames(const std::string& table);

}  // namespace shipland::recording
