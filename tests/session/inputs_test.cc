// Input expansion: files, folders (sorted, --recursive), glob patterns and manifests.

#include "pbdvr/session/inputs.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "testing/library_error.h"
#include "testing/temp_dir.h"

#include "pbdvr/core/error.h"

namespace pbdvr::session {
namespace {
namespace fs = std::filesystem;

class Inputs : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::SuiteTempPath("inputs",
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string P(const std::string& rel) const { return root_ + "/" + rel; }
  void Touch(const std::string& rel, const std::string& text = "demo,t,x,y,z\n") const {
    fs::create_directories(fs::path(P(rel)).parent_path());
    std::ofstream(P(rel)) << text;
  }
  std::vector<std::string> Paths(const InputList& l) const {
    std::vector<std::string> out;
    for (const auto& i : l.inputs) out.push_back(fs::relative(i.path, root_).generic_string());
    return out;
  }
  std::string ErrorOf(const std::vector<std::string>& args, ExpandOptions o = {}) const {
    try {
      ExpandInputs(args, o);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  std::string root_;
};

TEST_F(Inputs, FolderGivesItsSessionsAndCsvSortedAndRecursiveAddsSubFolders) {
  for (const char* f : {"s/b.db", "s/a10.csv", "s/a2.csv", "s/notes.txt", "s/.hidden.csv",
                        "s/sub/c.db", "s/.git/x.csv", "s/Z.db"}) {
    Touch(f);
  }
  fs::create_directory(P("s/folder.csv"));  // a folder with a data name is not a file
  EXPECT_EQ(Paths(ExpandInputs({P("s")})),
            (std::vector<std::string>{"s/Z.db", "s/a10.csv", "s/a2.csv", "s/b.db"}));
  ExpandOptions rec;
  rec.recursive = true;
  EXPECT_EQ(Paths(ExpandInputs({P("s/")}, rec)),
            (std::vector<std::string>{"s/Z.db", "s/a10.csv", "s/a2.csv", "s/b.db", "s/sub/c.db"}));
  ExpandOptions db_only;
  db_only.extensions = {".db"};
  EXPECT_EQ(Paths(ExpandInputs({P("s")}, db_only)), (std::vector<std::string>{"s/Z.db", "s/b.db"}));
  // Files keep the order given; a folder is expanded where it stands.
  EXPECT_EQ(Paths(ExpandInputs({P("s/b.db"), P("s/sub")})),
            (std::vector<std::string>{"s/b.db", "s/sub/c.db"}));
}

TEST_F(Inputs, GlobPatternsTheShellLeftAreExpandedSorted) {
  for (const char* f : {"g/t3.db", "g/t1.db", "g/t2.csv"}) Touch(f);
  EXPECT_EQ(Paths(ExpandInputs({P("g/t*.db")})), (std::vector<std::string>{"g/t1.db", "g/t3.db"}));
  EXPECT_NE(ErrorOf({P("g/q*.db")}).find("no file matches"), std::string::npos);
}

TEST_F(Inputs, ManifestRowsCarryTheirColumnsAndPathsAreRelativeToTheManifest) {
  Touch("m/data/s01.db");
  Touch("m/data/s02.db");
  Touch("m/more/x.csv");
  Touch("m/more/y.csv");
  Touch("m/manifest.csv",
        "# a comment\npath,subject,condition\ndata/s02.db,s02,vr\ndata/s01.db,s01,real\n"
        "more,s03,vr\n");
  Touch("m/other.csv", "path,block\n" + P("extra.db") + ",7\n");
  Touch("extra.db");
  const InputList l = ExpandInputs({P("m/manifest.csv"), P("m/other.csv")});
  EXPECT_EQ(Paths(l), (std::vector<std::string>{"m/data/s02.db", "m/data/s01.db", "m/more/x.csv",
                                                "m/more/y.csv", "extra.db"}));
  EXPECT_EQ(l.label_names, (std::vector<std::string>{"subject", "condition", "block"}));
  EXPECT_EQ(l.Row(l.inputs[0].labels), (std::vector<std::string>{"s02", "vr", ""}));
  EXPECT_EQ(l.Row(l.inputs[3].labels), (std::vector<std::string>{"s03", "vr", ""}));
  EXPECT_EQ(l.Row(l.inputs[4].labels), (std::vector<std::string>{"", "", "7"}));
  EXPECT_TRUE(IsManifestCsv(P("m/manifest.csv")));
  EXPECT_FALSE(IsManifestCsv(P("m/more/x.csv")));
}

TEST_F(Inputs, ProblemsAreOneLineNamingThePath) {
  Touch("e/a.db");
  Touch("e/manifest.csv", "path,subject\na.db,s1\nmissing.db,s2\n");
  Touch("e/nest.csv", "path,subject\nmanifest.csv,s1\n");
  fs::create_directories(P("empty"));
  Touch("f/manifest.csv", "path\nx.db\n");
  Touch("dup.csv", "path\ne/a.db\n");
  const struct {
    std::vector<std::string> args;
    std::string expect;
  } cases[] = {
      {{P("e/manifest.csv")}, "manifest.csv:3: names '"},
      {{P("e/nest.csv")}, "manifests do not nest"},
      {{P("empty")}, "is a folder without .db or .csv files (sub-folders are read with"},
      {{P("f")}, "a manifest inside the folder"},
      {{P("e/a.db"), P("e/a.db")}, "given twice"},
      {{P("e/a.db"), P("dup.csv")}, "given twice"},
      {{P("nothing.db")}, "nothing.db: no such file or folder"},
  };
  for (const auto& c : cases) {
    const std::string e = ErrorOf(c.args);
    EXPECT_NE(e.find(c.expect), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_EQ(pbdvr::testing::LibraryErrorOf([] { ExpandInputs({}); }), "no input given");
}

}  // namespace
}  // namespace pbdvr::session
