#include "pbdvr/session/sqlite_db.h"

#include <cstring>

#include <fmt/format.h>

#include "pbdvr/core/error.h"

namespace pbdvr::session::internal {

void ThrowSqlite(sqlite3* db, int rc, const std::string& path, const std::string& what) {
  const int primary = rc & 0xff;
  const char* msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  switch (primary) {
    case SQLITE_NOTADB:
      Fail("{}: not a session file (not an SQLite database)", path);
    case SQLITE_CORRUPT:
      Fail("{}: session file is corrupted ({}): {}", path, what, msg);
    case SQLITE_FULL:
      Fail("{}: disk full while {}; the file keeps everything up to the last commit", path, what);
    case SQLITE_IOERR:
      Fail("{}: I/O error while {} ({})", path, what, msg);
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      Fail("{}: session file is locked by another process ({})", path, what);
    case SQLITE_CANTOPEN:
      Fail("{}: cannot open session file ({})", path, msg);
    default:
      Fail("{}: {}: {}", path, what, msg);
  }
}

Statement::Statement(sqlite3* db, const std::string& sql, const std::string& path)
    : db_(db), path_(path) {
  const int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr);
  if (rc != SQLITE_OK) ThrowSqlite(db, rc, path, "reading the schema");
}

Statement::~Statement() {
  if (stmt_) sqlite3_finalize(stmt_);
}

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_), stmt_(other.stmt_), path_(std::move(other.path_)) {
  other.stmt_ = nullptr;
}

Statement& Statement::Bind(int index, int64_t value) {
  sqlite3_bind_int64(stmt_, index, value);
  return *this;
}
Statement& Statement::Bind(int index, double value) {
  sqlite3_bind_double(stmt_, index, value);
  return *this;
}
Statement& Statement::Bind(int index, const std::string& value) {
  sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::BindBlob(int index, const void* data, size_t size) {
  sqlite3_bind_blob(stmt_, index, size ? data : "", static_cast<int>(size), SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::BindNull(int index) {
  sqlite3_bind_null(stmt_, index);
  return *this;
}

bool Statement::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  ThrowSqlite(db_, rc, path_, "accessing the session");
}

void Statement::Run() {
  while (Step()) {
  }
  Reset();
}

void Statement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

int64_t Statement::Int(int col) const { return sqlite3_column_int64(stmt_, col); }
double Statement::Real(int col) const { return sqlite3_column_double(stmt_, col); }
std::string Statement::Text(int col) const {
  const unsigned char* t = sqlite3_column_text(stmt_, col);
  return t ? std::string(reinterpret_cast<const char*>(t),
                         static_cast<size_t>(sqlite3_column_bytes(stmt_, col)))
           : std::string();
}
std::vector<uint8_t> Statement::Blob(int col) const {
  const void* b = sqlite3_column_blob(stmt_, col);
  const int n = sqlite3_column_bytes(stmt_, col);
  if (!b || n <= 0) return {};
  const auto* p = static_cast<const uint8_t*>(b);
  return std::vector<uint8_t>(p, p + n);
}
bool Statement::IsNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }

Database::Database(const std::string& path, Mode mode) : path_(path) {
  int flags = SQLITE_OPEN_NOMUTEX;
  switch (mode) {
    case Mode::kCreate:
      flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
      break;
    case Mode::kReadWrite:
      flags |= SQLITE_OPEN_READWRITE;
      break;
    case Mode::kReadOnly:
      flags |= SQLITE_OPEN_READONLY;
      break;
  }
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    if (db_) sqlite3_close(db_);
    db_ = nullptr;
    Fail("{}: cannot open session file ({})", path, msg);
  }
  sqlite3_busy_timeout(db_, 2000);
  sqlite3_extended_result_codes(db_, 1);
}

Database::~Database() { Close(); }

void Database::Close() {
  if (db_) sqlite3_close_v2(db_);
  db_ = nullptr;
}

void Database::Exec(const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    sqlite3_free(err);
    ThrowSqlite(db_, rc, path_, "writing the session");
  }
}

std::vector<uint8_t> PackDoubles(const double* values, size_t n) {
  static_assert(sizeof(double) == 8);
  std::vector<uint8_t> out(n * 8);
  std::memcpy(out.data(), values, n * 8);  // x86-64 and ARM64 are little-endian
  return out;
}

std::vector<double> UnpackDoubles(const std::vector<uint8_t>& blob, size_t expected_n,
                                  const std::string& path, const std::string& what) {
  if (blob.size() % 8 != 0 || (expected_n && blob.size() != expected_n * 8)) {
    Fail("{}: corrupted {} (blob of {} bytes, expected {})", path, what, blob.size(),
         expected_n ? expected_n * 8 : (blob.size() / 8 + 1) * 8);
  }
  std::vector<double> out(blob.size() / 8);
  if (!out.empty()) std::memcpy(out.data(), blob.data(), blob.size());
  return out;
}

}  // namespace pbdvr::session::internal
