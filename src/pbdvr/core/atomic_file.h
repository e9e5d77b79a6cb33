#pragma once
// Outputs appear whole or not at all: everything is written to a temporary beside its final
// path and renamed into place on Commit(). A command that fails (or throws) leaves nothing.

#include <fstream>
#include <string>
#include <string_view>

namespace pbdvr {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();  // removes the temporary unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& temp_path() const { return temp_path_; }
  const std::string& path() const { return path_; }
  // Flushes, fsyncs and renames the temporary onto path(); throws pbdvr::Error on failure.
  // A new file inside an open AtomicDir is its own temporary (temp_path() == path()): the
  // folder's Commit syncs it with the others.
  void Commit();

 private:
  std::string path_, temp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

void WriteFileAtomic(const std::string& path, std::string_view contents);

// A temporary path beside `path` for writers that are not streams (SQLite): the caller writes
// there, then calls CommitTempPath. The destructor removes the temporary (and SQLite's -wal and
// -shm side files) unless committed.
class AtomicPath {
 public:
  explicit AtomicPath(std::string path);
  ~AtomicPath();
  AtomicPath(const AtomicPath&) = delete;
  AtomicPath& operator=(const AtomicPath&) = delete;
  const std::string& temp_path() const { return temp_path_; }
  const std::string& path() const { return path_; }
  void Commit();

 private:
  std::string path_, temp_path_;
  bool committed_ = false;
};

// An output directory built in a temporary sibling and swapped into place on Commit(): an
// existing directory of the same name is replaced only when the new one is complete.
class AtomicDir {
 public:
  explicit AtomicDir(std::string dir);
  ~AtomicDir();
  AtomicDir(const AtomicDir&) = delete;
  AtomicDir& operator=(const AtomicDir&) = delete;
  // Path of `relative` inside the temporary directory (parent folders are created).
  std::string Path(std::string_view relative) const;
  const std::string& temp_dir() const { return temp_dir_; }
  const std::string& dir() const { return dir_; }
  // Syncs every file in the temporary folder to disk (their own Commit() leaves that to this),
  // then swaps it into place.
  void Commit();

 private:
  void Close();  // stops deferring the syncs of files inside
  std::string dir_, temp_dir_;
  bool committed_ = false;
};

// Reads a whole file; throws pbdvr::Error naming it when it cannot be read.
std::string ReadFile(const std::string& path);

// Inputs are regular files: throws pbdvr::Error (one line, naming `path` and what it is) when
// `path` is missing, a folder ("walks.csv is a folder: expected a CSV file"), a FIFO, a
// character or block device or a socket. Checked before opening, because opening a FIFO for
// reading waits for a writer and a device such as /dev/zero never ends. `expected` completes
// "expected ..." in the message, e.g. "a CSV file" or "a session file".
void RequireRegularFile(const std::string& path, std::string_view expected = "a file");

// Reads a whole regular file (RequireRegularFile first, then the bytes). `expected` as above.
std::string ReadRegularFile(const std::string& path, std::string_view expected = "a file");

}  // namespace pbdvr
