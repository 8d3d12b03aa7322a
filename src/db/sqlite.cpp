#include "sqlite.hpp"

namespace mopred::db::sql {

void fail(sqlite3* db, int rc, const std::string& where) {
  const int primary = rc & 0xFF;
  std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  std::string file = db && sqlite3_db_filename(db, "main") ? sqlite3_db_filename(db, "main") : "";
  if (file.empty()) file = "<database>";
  if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED)
    throw DatabaseError(DatabaseError::Kind::Locked,
                        file + ": database is locked by another connection (" + msg + ") during " +
                            where + "; retry when the other writer has finished");
  if (primary == SQLITE_NOTADB)
    throw DatabaseError(DatabaseError::Kind::NotADatabase,
                        file + ": not an SQLite database (" + msg + ")");
  if (primary == SQLITE_CORRUPT)
    throw DatabaseError(DatabaseError::Kind::Corrupt, file + ": database is corrupted (" + msg + ")");
  if (primary == SQLITE_READONLY)
    throw DatabaseError(DatabaseError::Kind::ReadOnly,
                        file + ": database is read-only (" + msg + ") during " + where);
  if (primary == SQLITE_CONSTRAINT)
    throw DatabaseError(DatabaseError::Kind::Invalid,
                        file + ": refused by the schema during " + where + ": " + msg);
  if (primary == SQLITE_CANTOPEN)
    throw DatabaseError(DatabaseError::Kind::CannotOpen, file + ": cannot open database (" + msg + ")");
  throw DatabaseError(DatabaseError::Kind::Other, file + ": SQLite error during " + where + ": " + msg);
}

Connection::Connection(const std::string& path, int flags) : path_(path) {
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw DatabaseError(DatabaseError::Kind::CannotOpen, path + ": cannot open database: " + msg);
  }
  sqlite3_extended_result_codes(db_, 0);
}

Connection::~Connection() {
  if (db_) sqlite3_close_v2(db_);
}

Connection& Connection::operator=(Connection&& o) noexcept {
  if (this != &o) {
    if (db_) sqlite3_close_v2(db_);
    db_ = o.db_;
    path_ = std::move(o.path_);
    o.db_ = nullptr;
  }
  return *this;
}

void Connection::exec(const std::string& sql_text) const {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql_text.c_str(), nullptr, nullptr, &err);
  if (err) sqlite3_free(err);
  if (rc != SQLITE_OK) fail(db_, rc, "'" + sql_text.substr(0, 60) + "'");
}

Statement::Statement(const Connection& c, std::string_view sql_text) : db_(c.get()), sql_(sql_text) {
  const int rc = sqlite3_prepare_v2(db_, sql_text.data(), static_cast<int>(sql_text.size()), &st_, nullptr);
  if (rc != SQLITE_OK) fail(db_, rc, "prepare '" + sql_.substr(0, 60) + "'");
}

Statement::~Statement() { sqlite3_finalize(st_); }

Statement& Statement::bind(int i, std::int64_t v) {
  const int rc = sqlite3_bind_int64(st_, i, v);
  if (rc != SQLITE_OK) fail(db_, rc, "bind");
  return *this;
}
Statement& Statement::bind(int i, double v) {
  const int rc = sqlite3_bind_double(st_, i, v);
  if (rc != SQLITE_OK) fail(db_, rc, "bind");
  return *this;
}
Statement& Statement::bind(int i, std::string_view v) {
  const int rc = sqlite3_bind_text64(st_, i, v.data(), v.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
  if (rc != SQLITE_OK) fail(db_, rc, "bind");
  return *this;
}
Statement& Statement::bind_blob(int i, std::span<const std::uint8_t> v) {
  const int rc = sqlite3_bind_blob64(st_, i, v.data(), v.size(), SQLITE_TRANSIENT);
  if (rc != SQLITE_OK) fail(db_, rc, "bind");
  return *this;
}
Statement& Statement::bind_null(int i) {
  const int rc = sqlite3_bind_null(st_, i);
  if (rc != SQLITE_OK) fail(db_, rc, "bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(st_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  sqlite3_reset(st_);
  fail(db_, rc, "'" + sql_.substr(0, 60) + "'");
}

void Statement::run() {
  while (step()) {
  }
}

void Statement::reset() {
  sqlite3_reset(st_);
  sqlite3_clear_bindings(st_);
}

bool Statement::is_null(int col) const { return sqlite3_column_type(st_, col) == SQLITE_NULL; }
std::int64_t Statement::int64(int col) const { return sqlite3_column_int64(st_, col); }
int Statement::int32(int col) const { return sqlite3_column_int(st_, col); }
double Statement::real(int col) const { return sqlite3_column_double(st_, col); }
std::optional<double> Statement::opt_real(int col) const {
  if (is_null(col)) return std::nullopt;
  return real(col);
}
std::string Statement::text(int col) const {
  const auto* p = sqlite3_column_text(st_, col);
  const int n = sqlite3_column_bytes(st_, col);
  return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n)) : std::string();
}
std::optional<std::string> Statement::opt_text(int col) const {
  if (is_null(col)) return std::nullopt;
  return text(col);
}
std::span<const std::uint8_t> Statement::blob(int col) const {
  const void* p = sqlite3_column_blob(st_, col);
  const int n = sqlite3_column_bytes(st_, col);
  if (!p) return {};
  return {static_cast<const std::uint8_t*>(p), static_cast<std::size_t>(n)};
}

Transaction::Transaction(const Connection& c) : c_(c) { c_.exec("BEGIN IMMEDIATE"); }
Transaction::~Transaction() {
  if (!done_) sqlite3_exec(c_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
}
void Transaction::commit() {
  c_.exec("COMMIT");
  done_ = true;
}

}  // namespace mopred::db::sql
