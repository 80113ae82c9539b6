// A thin RAII wrapper over sqlite3; every failure throws RecordingError naming the file and
// what SQLite said.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>

#include "shipland/recording/recording.hpp"

namespace shipland::recording {

class Database {
 public:
  Database(const std::string& path, bool writable);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void Exec(const std::string& sql);
  sqlite3* get() const { return db_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void Fail(const std::string& what) const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(Database& db, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void Bind(int index, double v);
  void Bind(int index, std::int64_t v);
  void Bind(int index, const std::string& v);
  bool Step();  // true while rows come; throws on error
  void Reset();
  int Columns() const;
  std::string ColumnName(int i) const;
  bool IsInteger(int i) const;
  bool IsNull(int i) const;
  bool IsText(int i) const;
  double Double(int i) const;
  std::int64_t Int(int i) const;
  std::string Text(int i) const;

 private:
  Database& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace shipland::recording
