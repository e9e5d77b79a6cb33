#include "pbdvr/core/atomic_file.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "testing/library_error.h"
#include "testing/temp_dir.h"

namespace pbdvr {
namespace {
namespace fs = std::filesystem;

// `name` in a new empty folder (the previous call's folder is removed).
fs::path Fresh(const std::string& name) {
  static std::unique_ptr<pbdvr::testing::TempDir> dir;
  dir.reset();
  dir = std::make_unique<pbdvr::testing::TempDir>();
  return dir->Path(name);
}

TEST(AtomicFile, NothingAppearsUntilCommit) {
  const fs::path p = Fresh("out.csv");
  {
    AtomicFile f(p.string());
    f.stream() << "partial";
    EXPECT_FALSE(fs::exists(p));
  }
  EXPECT_TRUE(fs::is_empty(p.parent_path()));
  WriteFileAtomic(p.string(), "whole");
  EXPECT_EQ(ReadFile(p.string()), "whole");
}

TEST(AtomicDir, ReplacesOnlyWhenComplete) {
  const fs::path d = Fresh("report");
  {
    AtomicDir dir(d.string());
    WriteFileAtomic(dir.Path("a/b.txt"), "1");
    EXPECT_FALSE(fs::exists(d));
    dir.Commit();
  }
  EXPECT_EQ(ReadFile((d / "a/b.txt").string()), "1");
  {
    AtomicDir dir(d.string());
    WriteFileAtomic(dir.Path("c.txt"), "2");
    // Not committed: the old folder stays as it was.
  }
  EXPECT_TRUE(fs::exists(d / "a/b.txt"));
  EXPECT_FALSE(fs::exists(d / "c.txt"));
  {
    AtomicDir dir(d.string());
    WriteFileAtomic(dir.Path("c.txt"), "2");
    dir.Commit();
  }
  EXPECT_FALSE(fs::exists(d / "a/b.txt"));
  EXPECT_TRUE(fs::exists(d / "c.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(d.parent_path()), fs::directory_iterator()), 1);
  EXPECT_THROW(ReadFile((d / "missing").string()), Error);
}

// Inside an open folder a new file is written under its own name; one given up leaves nothing,
// and one written again over a committed one goes through a temporary (the first stays whole
// should the second fail).
TEST(AtomicDir, FilesInsideAreWrittenInPlace) {
  const fs::path d = Fresh("learned");
  {
    AtomicDir dir(d.string());
    {
      AtomicFile f(dir.Path("a.csv"));
      EXPECT_EQ(f.temp_path(), f.path());
      f.stream() << "1";
      f.Commit();
    }
    {
      AtomicFile f(dir.Path("given_up.csv"));
      f.stream() << "partial";
    }
    {
      AtomicFile f(dir.Path("a.csv"));
      EXPECT_NE(f.temp_path(), f.path());
      f.stream() << "not committed";
    }
    dir.Commit();
  }
  EXPECT_EQ(ReadFile((d / "a.csv").string()), "1");
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);
  EXPECT_EQ(std::distance(fs::directory_iterator(d.parent_path()), fs::directory_iterator()), 1);
}

// An empty path is a library Error (issue 17): the CLI and the bindings know whether it was typed.
TEST(AtomicFile, EmptyPathsAreLibraryErrors) {
  using pbdvr::testing::LibraryErrorOf;
  EXPECT_EQ(LibraryErrorOf([] { AtomicFile f(""); }), "empty output path");
  EXPECT_EQ(LibraryErrorOf([] { AtomicPath p(""); }), "empty output path");
  EXPECT_EQ(LibraryErrorOf([] { AtomicDir d(""); }), "empty output folder");
  EXPECT_EQ(LibraryErrorOf([] { RequireRegularFile("", "a file"); }), "empty input path");
}

}  // namespace
}  // namespace pbdvr
