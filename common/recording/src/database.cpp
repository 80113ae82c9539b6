#include "shipland/recording/database.hpp"

namespace shipland::recording {

Database::Database(const std::string& path, bool writable) : path_(path) {
  const int flags = writable ? (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) : SQLITE_OPEN_READONLY;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw RecordingError(path + ": cannot open: " + msg);
  }
  // Another connection (someone reading a live recording) may hold a lock for a moment: wait
  // for it rather than fail. A recorder once failed to start on "database is locked" because a
  // reader opened the new file just as the recorder switched it to WAL.
  sqlite3_busy_timeout(db_, 5000);
}

Database::~Database() {
  if (db_ != nullptr) sqlite3_close(db_);
}

void Database::Fail(const std::string& what) const {
  throw RecordingError(path_ + ": " + what + ": " + sqlite3_errmsg(db_));
}

void Database::Exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "error";
    sqlite3_free(err);
    throw RecordingError(path_ + ": " + msg + " (in: " + sql.substr(0, 80) + ")");
  }
}

Statement::Statement(Database& db, const std::string& sql) : db_(db) {
  if (sqlite3_prepare_v2(db.get(), sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
    db.Fail("cannot prepare '" + sql.substr(0, 80) + "'");
  }
}

Statement::~Statement() {
  sqlite3_finalize(stmt_);
}

void Statement::Bind(int i, double v) {
  sqlite3_bind_double(stmt_, i, v);
}
void Statement::Bind(int i, std::int64_t v) {
  sqlite3_bind_int64(stmt_, i, v);
}
void Statement::Bind(int i, const std::string& v) {
  sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}

bool Statement::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_.Fail("query failed");
}

void Statement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

int Statement::Columns() const {
  return sqlite3_column_count(stmt_);
}
std::string Statement::ColumnName(int i) const {
  return sqlite3_column_name(stmt_, i);
}
bool Statement::IsInteger(int i) const {
  return sqlite3_column_type(stmt_, i) == SQLITE_INTEGER;
}
bool Statement::IsText(int i) const {
  return sqlite3_column_type(stmt_, i) == SQLITE_TEXT;
}
bool Statement::IsNull(int i) const {
  return sqlite3_column_type(stmt_, i) == SQLITE_NULL;
}
double Statement::Double(int i) const {
  return sqlite3_column_double(stmt_, i);
}
std::int64_t Statement::Int(int i) const {
  return sqlite3_column_int64(stmt_, i);
}
std::string Statement::Text(int i) const {
  const unsigned char* t = sqlite3_column_text(stmt_, i);
  return t ? reinterpret_cast<const char*>(t) : "";
}

}  // namespace shipland::recording
