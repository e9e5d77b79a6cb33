#include "pbdvr/core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <vector>

#include "pbdvr/core/error.h"
#include "pbdvr/core/memory.h"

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

// The temporary folders of the AtomicDirs not yet committed. A file written inside one is
// synced by that folder's Commit, together with the others, not on its own: each fsync on ext4
// waits for a journal commit of its own: 13 files of learn's sizes took 6-11 ms one by one and
// 3 ms together on the 2-core machine's ext4 disk.
std::mutex g_open_dirs_mutex;
std::vector<std::string> g_open_dirs;

bool InsideOpenDir(const std::string& path) {
  const std::lock_guard<std::mutex> lock(g_open_dirs_mutex);
  return std::any_of(g_open_dirs.begin(), g_open_dirs.end(), [&](const std::string& dir) {
    return path.size() > dir.size() && path.compare(0, dir.size(), dir) == 0 &&
           path[dir.size()] == '/';
  });
}

// A finished file's data on disk before it is renamed into place (an AtomicDir's does it for
// the files inside it).
void SyncFinishedFile(const std::string& path) {
  if (!InsideOpenDir(path)) FsyncPath(path);
}

// Every regular file under `dir` on disk: writeback started for a batch of them first, so that
// their fsyncs share journal commits.
void SyncTree(const std::string& dir) {
  std::error_code ec;
  std::vector<int> fds;
  const auto sync_all = [&] {
    for (int fd : fds) ::sync_file_range(fd, 0, 0, SYNC_FILE_RANGE_WRITE);
    for (int fd : fds) ::fsync(fd), ::close(fd);
    fds.clear();
  };
  for (const auto& entry : fs::recursive_directory_iterator(dir, ec)) {
    if (!entry.is_regular_file(ec)) continue;
    const int fd = ::open(entry.path().c_str(), O_RDONLY | O_CLOEXEC);
    if (fd >= 0) fds.push_back(fd);
    if (fds.size() == 256) sync_all();  // well under the open-file limit
  }
  sync_all();
}

void RemoveQuietly(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw Error("empty output path");
  const fs::file_status status = fs::status(path_);  // one stat for both questions below
  if (fs::is_directory(status)) Fail("{} is a folder: expected a file to write", path_);
  EnsureParent(path_);
  // A new file inside an open AtomicDir is written under its own name: the folder is what
  // appears whole, and a failure removes the file (the folder too, uncommitted). A rename per
  // file was 13 of a learn's syscalls for nothing.
  temp_path_ = InsideOpenDir(path_) && !fs::exists(status) ? path_ : TempSibling(path_, "tmp");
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
  if (temp_path_ != path_) {
    SyncFinishedFile(temp_path_);
    std::error_code ec;
    fs::rename(temp_path_, path_, ec);
    if (ec) Fail("{}: cannot move output into place: {}", path_, ec.message());
  }
  committed_ = true;
}

void WriteFileAtomic(const std::string& path, std::string_view contents) {
  AtomicFile f(path);
  f.stream() << contents;
  f.Commit();
}

AtomicPath::AtomicPath(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw Error("empty output path");
  if (fs::is_directory(path_)) Fail("{} is a folder: expected a file to write", path_);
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
  SyncFinishedFile(temp_path_);
  std::error_code ec;
  fs::rename(temp_path_, path_, ec);
  if (ec) Fail("{}: cannot move output into place: {}", path_, ec.message());
  committed_ = true;
}

AtomicDir::AtomicDir(std::string dir) : dir_(std::move(dir)) {
  if (dir_.empty()) throw Error("empty output folder");
  while (dir_.size() > 1 && dir_.back() == '/') dir_.pop_back();
  EnsureParent(dir_);
  if (fs::exists(dir_) && !fs::is_directory(dir_)) {
    Fail(
        "{} is a file: expected a folder to write the outputs in (give a new or existing "
        "folder)",
        dir_);
  }
  temp_dir_ = TempSibling(dir_, "tmpdir");
  std::error_code ec;
  fs::remove_all(temp_dir_, ec);
  fs::create_directories(temp_dir_, ec);
  if (ec) Fail("{}: cannot create folder: {}", temp_dir_, ec.message());
  const std::lock_guard<std::mutex> lock(g_open_dirs_mutex);
  g_open_dirs.push_back(temp_dir_);
}

AtomicDir::~AtomicDir() {
  Close();
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(temp_dir_, ec);
  }
}

void AtomicDir::Close() {
  const std::lock_guard<std::mutex> lock(g_open_dirs_mutex);
  const auto it = std::find(g_open_dirs.begin(), g_open_dirs.end(), temp_dir_);
  if (it != g_open_dirs.end()) g_open_dirs.erase(it);
}

std::string AtomicDir::Path(std::string_view relative) const {
  const fs::path p = fs::path(temp_dir_) / relative;
  EnsureParent(p.string());
  return p.string();
}

void AtomicDir::Commit() {
  Close();
  SyncTree(temp_dir_);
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

std::string ReadFile(const std::string& path) { return ReadRegularFile(path); }

namespace {

// What a non-regular file is, for the message; empty for a regular file.
std::string KindOf(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a named pipe (FIFO)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void FailKind(const std::string& path, const std::string& kind,
                           std::string_view expected) {
  if (kind == "a folder") {
    Fail("{} is a folder: expected {}", path, expected);
  }
  Fail(
      "{} is {}, not a regular file: expected {} (refused: reading it could block or never "
      "end)",
      path, kind, expected);
}

}  // namespace

void RequireRegularFile(const std::string& path, std::string_view expected) {
  if (path.empty()) throw Error("empty input path");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) Fail("{}: no such file", path);
    Fail("{}: cannot open for reading: {}", path, std::strerror(errno));
  }
  if (const std::string kind = KindOf(st.st_mode); !kind.empty()) FailKind(path, kind, expected);
}

std::string ReadRegularFile(const std::string& path, std::string_view expected) {
  RequireRegularFile(path, expected);
  // O_NONBLOCK: should the path have been swapped for a FIFO since the check, open() returns at
  // once instead of waiting for a writer; fstat then refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) Fail("{}: cannot open for reading: {}", path, std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !KindOf(st.st_mode).empty()) {
    const std::string kind = KindOf(st.st_mode);
    ::close(fd);
    FailKind(path, kind.empty() ? "not a regular file" : kind, expected);
  }
  std::string data;
  data.reserve(static_cast<size_t>(st.st_size));
  AdviseHugePages(data.data(), data.capacity());
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      Fail("{}: read error: {}", path, std::strerror(err));
    }
    data.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return data;
}

}  // namespace pbdvr
