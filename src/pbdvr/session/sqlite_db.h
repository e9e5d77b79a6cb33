#pragma once
// A thin RAII layer over the SQLite C API for the session store. Every failure becomes a
// pbdvr::Error naming the session file and what SQLite said.

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pbdvr::session::internal {

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& path);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement(Statement&& other) noexcept;

  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, double value);
  Statement& Bind(int index, const std::string& value);
  Statement& BindBlob(int index, const void* data, size_t size);
  Statement& BindNull(int index);
  // Steps once: true while a row is available, false when done. Throws on error.
  bool Step();
  // Steps to completion and resets for the next use.
  void Run();
  void Reset();

  int64_t Int(int col) const;
  double Real(int col) const;
  std::string Text(int col) const;
  std::vector<uint8_t> Blob(int col) const;
  bool IsNull(int col) const;

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
  std::string path_;
};

class Database {
 public:
  enum class Mode { kCreate, kReadWrite, kReadOnly };
  Database(const std::string& path, Mode mode);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void Exec(const std::string& sql);
  Statement Prepare(const std::string& sql) const { return Statement(db_, sql, path_); }
  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }
  void Close();

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

// Throws a pbdvr::Error for a failed SQLite call, translating the common codes into words a
// user can act on (not a database, disk full, locked, corrupt).
[[noreturn]] void ThrowSqlite(sqlite3* db, int rc, const std::string& path,
                              const std::string& what);

// Poses and vectors are stored as little-endian float64 arrays.
std::vector<uint8_t> PackDoubles(const double* values, size_t n);
std::vector<double> UnpackDoubles(const std::vector<uint8_t>& blob, size_t expected_n,
                                  const std::string& path, const std::string& what);

}  // namespace pbdvr::session::internal
