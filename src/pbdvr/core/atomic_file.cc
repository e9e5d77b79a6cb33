#include "pbdvr/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "pbdvr/core/error.h"

namespace pbdvr {
namespace fs = std::filesystem;
namespace {

std::string TempSibling(const std::string& path, std::string_view tag) {
  const fs::path p(path);
  const std::string stem = p.filename().string();
  return (p.parent_path() / fmt::format(".{}.{}-{}", stem, tag, ::getpid())).string();
}

void EnsureParent(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) Fail("{}: cannot create folder '{}': {}", path, parent.string(), ec.message());
}

void FsyncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

void RemoveQuietly(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw UsageError("empty output path");
  EnsureParent(path_);
  temp_path_ = TempSibling(path_, "tmp");
  out_.open(temp_path_, std::ios::binary | std::ios::trunc);
  if (!out_) Fail("{}: cannot open for writing: {}", path_, std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    RemoveQuietly(temp_path_);
  }
}

void AtomicFile::Commit() {
  out_.flush();
  if (!out_) Fail("{}: write failed (disk full?)", path_);
  out_.close();
  FsyncPath(temp_path_);
  std::error_code ec;
  fs::rename(temp_path_, path_, ec);
  if (ec) Fail("{}: cannot move output into place: {}", path_, ec.message());
  committed_ = true;
}

void WriteFileAtomic(const std::string& path, std::string_view contents) {
  AtomicFile f(path);
  f.stream() << contents;
  f.Commit();
}

AtomicPath::AtomicPath(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw UsageError("empty output path");
  EnsureParent(path_);
  temp_path_ = TempSibling(path_, "tmp");
  for (const char* side : {"", "-wal", "-shm", "-journal"}) RemoveQuietly(temp_path_ + side);
}

AtomicPath::~AtomicPath() {
  if (!committed_) {
    for (const char* side : {"", "-wal", "-shm", "-journal"}) RemoveQuietly(temp_path_ + side);
  }
}

void AtomicPath::Commit() {
  FsyncPath(temp_path_);
  std::error_code ec;
  fs::rename(temp_path_, path_, ec);
  if (ec) Fail("{}: cannot move output into place: {}", path_, ec.message());
  committed_ = true;
}

AtomicDir::AtomicDir(std::string dir) : dir_(std::move(dir)) {
  if (dir_.empty()) throw UsageError("empty output folder");
  while (dir_.size() > 1 && dir_.back() == '/') dir_.pop_back();
  EnsureParent(dir_);
  if (fs::exists(dir_) && !fs::is_directory(dir_)) Fail("{}: exists and is not a folder", dir_);
  temp_dir_ = TempSibling(dir_, "tmpdir");
  std::error_code ec;
  fs::remove_all(temp_dir_, ec);
  fs::create_directories(temp_dir_, ec);
  if (ec) Fail("{}: cannot create folder: {}", temp_dir_, ec.message());
}

AtomicDir::~AtomicDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(temp_dir_, ec);
  }
}

std::string AtomicDir::Path(std::string_view relative) const {
  const fs::path p = fs::path(temp_dir_) / relative;
  EnsureParent(p.string());
  return p.string();
}

void AtomicDir::Commit() {
  std::error_code ec;
  const std::string old = TempSibling(dir_, "old");
  fs::remove_all(old, ec);
  const bool had = fs::exists(dir_);
  if (had) {
    fs::rename(dir_, old, ec);
    if (ec) Fail("{}: cannot replace folder: {}", dir_, ec.message());
  }
  fs::rename(temp_dir_, dir_, ec);
  if (ec) {
    if (had) fs::rename(old, dir_, ec);
    Fail("{}: cannot move output folder into place: {}", dir_, ec.message());
  }
  if (had) fs::remove_all(old, ec);
  committed_ = true;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail("{}: cannot open for reading", path);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) Fail("{}: read error", path);
  return ss.str();
}

}  // namespace pbdvr
