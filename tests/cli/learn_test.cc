// End-to-end tests of `pbdvr demos`, `pbdvr cluster` and `pbdvr learn`.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

class LearnCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const auto r = RunPbdvr({"synth", "ch4-exp4", "--seed", "1", "-o", dir_->Path("exp4.csv")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Exp4() { return dir_->Path("exp4.csv"); }
  static TempDir* dir_;
};
TempDir* LearnCli::dir_ = nullptr;

// A demonstrations CSV of `demos` straight lines of `n` samples with an optional bad cell.
std::string LinesCsv(int demos, int n) {
  std::string s = "demo,t,x,y,z\n";
  for (int d = 0; d < demos; ++d) {
    for (int k = 0; k < n; ++k) {
      const double u = static_cast<double>(k) / (n - 1);
      s += std::to_string(d) + "," + std::to_string(0.02 * k) + "," + std::to_string(0.5 * u) +
           "," + std::to_string(0.01 * d + 0.05 * std::sin(6.28 * u * (1 + d % 2))) + ",0.1\n";
    }
  }
  return s;
}

TEST_F(LearnCli, ClusterWritesClustersAndLinkage) {
  TempDir t;
  const auto r = RunPbdvr({"cluster", Exp4(), "--threshold", "0.05", "-o", t.Path("c.csv"),
                           "--linkage", t.Path("z.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(CountLines(r.out), 1);
  EXPECT_EQ(ReadText(t.Path("c.csv")),
            "demo,cluster\n1,1\n2,2\n3,3\n4,3\n5,2\n6,1\n7,3\n8,1\n9,3\n10,1\n11,2\n12,1\n");
  const std::string z = ReadText(t.Path("z.csv"));
  EXPECT_EQ(z.substr(0, 25), "left,right,distance,size\n");
  EXPECT_EQ(CountLines(z), 12);  // header + m - 1 merges
  // The last merge joins everything: size 12 with id 2m - 3 = 21 on the right.
  EXPECT_NE(z.find(",21,"), std::string::npos);
  // Cut by count instead, with arclength equalization.
  const auto k = RunPbdvr(
      {"cluster", Exp4(), "--num-clusters", "2", "--equalize", "arclength", "-o", t.Path("k.csv")});
  ASSERT_EQ(k.exit_code, 0) << k.err;
  EXPECT_NE(k.out.find("2 clusters"), std::string::npos) << k.out;
}

TEST_F(LearnCli, LearnWritesEveryOutput) {
  TempDir t;
  const std::string out = t.Path("learn");
  const auto r = RunPbdvr({"learn", Exp4(), "--config",
                           std::string(PBDVR_SOURCE_DIR) + "/experiments/ch4-exp4.toml", "--seed",
                           "3", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"clusters.csv", "linkage.csv", "selection.csv", "convergence.csv",
                        "config.toml", "summary.json", "trajectory_1.json", "trajectory_1.csv",
                        "trajectory_2.json", "trajectory_3.json"}) {
    EXPECT_TRUE(Exists(out + "/" + f)) << f;
  }
  const std::string sel = ReadText(out + "/selection.csv");
  EXPECT_EQ(sel.substr(0, 30), "cluster,demo,loglik,selected\n1");
  EXPECT_EQ(CountLines(sel), 13);
  EXPECT_EQ(sel.find("nan"), std::string::npos);
  const std::string conv = ReadText(out + "/convergence.csv");
  EXPECT_EQ(conv.substr(0, 25), "cluster,iteration,loglik\n");
  const std::string config = ReadText(out + "/config.toml");
  EXPECT_NE(config.find("# seed: 3"), std::string::npos);
  EXPECT_NE(config.find("states = 10"), std::string::npos);
  // The same command twice gives the same bytes.
  const auto again = RunPbdvr({"learn", Exp4(), "--config",
                               std::string(PBDVR_SOURCE_DIR) + "/experiments/ch4-exp4.toml",
                               "--seed", "3", "-o", t.Path("again")});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(ReadText(t.Path("again") + "/selection.csv"), sel);
  EXPECT_EQ(ReadText(t.Path("again") + "/trajectory_2.csv"), ReadText(out + "/trajectory_2.csv"));
}

TEST_F(LearnCli, DemosCopiesCsvInput) {
  TempDir t;
  const auto r = RunPbdvr({"demos", Exp4(), "-o", t.Path("d.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("12 demonstrations"), std::string::npos) << r.out;
  const auto c = RunPbdvr({"cluster", t.Path("d.csv"), "-o", t.Path("c.csv")});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(ReadText(t.Path("c.csv")).substr(0, 21), "demo,cluster\n1,1\n2,2\n");
}

TEST_F(LearnCli, UsageErrors) {
  TempDir t;
  auto r = RunPbdvr(
      {"cluster", Exp4(), "--threshold", "0.1", "--num-clusters", "2", "-o", t.Path("c.csv")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = RunPbdvr({"learn", Exp4(), "--select.mode", "bogus", "-o", t.Path("l")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = RunPbdvr({"cluster", Exp4(), "--threshold", "-1", "-o", t.Path("c.csv")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = RunPbdvr({"learn", Exp4()});  // no -o
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(ListDir(t.dir()).empty());
}

// Old names (issue 17: random_seed, errbound) are one-line errors naming the new ones; --seed
// stays the short flag of learn.random_seed.
TEST_F(LearnCli, RenamedOptionsNameTheNewOnes) {
  TempDir t;
  ExpectOneLineError(RunPbdvr({"learn", Exp4(), "--learn.seed", "3", "-o", t.Path("l")}), 2,
                     "--learn.seed was renamed --learn.random_seed");
  ExpectOneLineError(RunPbdvr({"cluster", Exp4(), "--learn.seed", "3", "-o", t.Path("c.csv")}), 2,
                     "--learn.seed was renamed --learn.random_seed");
  ExpectOneLineError(RunPbdvr({"learn", Exp4(), "--fit.method", "bound", "-o", t.Path("l")}), 2,
                     "option 'fit.method': 'bound' was renamed 'errbound'");
  WriteText(t.Path("old.toml"), "[learn]\nseed = 3\n");
  ExpectOneLineError(
      RunPbdvr({"cluster", Exp4(), "--config", t.Path("old.toml"), "-o", t.Path("c.csv")}), 1,
      "old.toml: [learn] 'seed' was renamed 'random_seed'");
  WriteText(t.Path("old_fit.toml"), "[fit]\nmethod = \"bound\"\n");
  ExpectOneLineError(
      RunPbdvr({"learn", Exp4(), "--config", t.Path("old_fit.toml"), "-o", t.Path("l")}), 1,
      "option 'fit.method': 'bound' was renamed 'errbound'");
  EXPECT_FALSE(Exists(t.Path("l")));
  EXPECT_FALSE(Exists(t.Path("c.csv")));
  const auto by_key =
      RunPbdvr({"cluster", Exp4(), "--learn.random_seed", "3", "-o", t.Path("key.csv")});
  ASSERT_EQ(by_key.exit_code, 0) << by_key.err;
  const auto by_alias = RunPbdvr({"cluster", Exp4(), "--seed", "3", "-o", t.Path("alias.csv")});
  ASSERT_EQ(by_alias.exit_code, 0) << by_alias.err;
  EXPECT_EQ(ReadText(t.Path("key.csv")), ReadText(t.Path("alias.csv")));
}

TEST_F(LearnCli, BadInputLeavesNothingBehind) {
  TempDir t;
  struct Case {
    std::string name, csv, needle;
  };
  std::string nan = LinesCsv(3, 80);
  nan.replace(nan.find("\n1,") + 1, nan.find('\n', nan.find("\n1,") + 1) - nan.find("\n1,") - 1,
              "1,0.0,nan,0,0");
  std::string unsorted = "demo,t,x,y,z\n0,0,0,0,0\n0,0.2,1,0,0\n0,0.1,2,0,0\n";
  const std::vector<Case> cases = {
      {"empty.csv", "", "empty"},
      {"nan.csv", nan, "nan.csv"},
      {"missing_x.csv", "demo,t,y,z\n0,0,0,0\n0,1,1,1\n", "x"},
      {"truncated.csv", "demo,t,x,y,z\n0,0,0,0,0\n0,0.1,1,0\n", "truncated.csv"},
      {"unsorted.csv", unsorted, "unsorted.csv"},
      {"one_sample.csv", "demo,t,x,y,z\n0,0,0,0,0\n1,0,0,0,1\n1,0.1,0,0,2\n", "sample"},
      {"short.csv", LinesCsv(3, 60), "STFT frames"},  // 5 frames < 10 states
  };
  for (const auto& c : cases) {
    const std::string in = t.Path(c.name);
    WriteText(in, c.csv);
    SCOPED_TRACE(c.name);
    ExpectOneLineError(RunPbdvr({"learn", in, "-o", t.Path("out")}), 1, c.needle);
    EXPECT_FALSE(Exists(t.Path("out")));
    if (c.name != "short.csv") {
      ExpectOneLineError(RunPbdvr({"cluster", in, "-o", t.Path("c.csv")}), 1, c.needle);
      EXPECT_FALSE(Exists(t.Path("c.csv")));
    }
  }
  ExpectOneLineError(RunPbdvr({"learn", t.Path("absent.csv"), "-o", t.Path("out")}), 1,
                     "absent.csv");
  ExpectOneLineError(RunPbdvr({"demos", t.Path("absent.csv"), "-o", t.Path("d.csv")}), 1,
                     "absent.csv");
  // A failed run does not touch an existing output folder.
  std::filesystem::create_directory(t.Path("keep"));
  WriteText(t.Path("keep") + "/old.txt", "old");
  ExpectOneLineError(RunPbdvr({"learn", t.Path("short.csv"), "-o", t.Path("keep")}), 1,
                     "STFT frames");
  EXPECT_EQ(ReadText(t.Path("keep") + "/old.txt"), "old");
}

TEST_F(LearnCli, DegenerateInputsGiveDocumentedResults) {
  TempDir t;
  // One demonstration: one cluster, selection skipped, one trajectory.
  WriteText(t.Path("one.csv"), LinesCsv(1, 120));
  auto r = RunPbdvr({"learn", t.Path("one.csv"), "-o", t.Path("one")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadText(t.Path("one") + "/selection.csv"), "cluster,demo,loglik,selected\n1,0,,1\n");
  EXPECT_TRUE(Exists(t.Path("one") + "/trajectory_1.json"));
  // Identical demonstrations: one cluster, finite scores, no NaN anywhere.
  std::string same = "demo,t,x,y,z\n";
  const std::string one = LinesCsv(1, 120).substr(13);
  for (int d = 0; d < 3; ++d) {
    std::string rows = one;
    for (size_t p = 0; p < rows.size(); p = rows.find('\n', p) + 1) rows[p] = '0' + d;
    same += rows;
  }
  WriteText(t.Path("same.csv"), same);
  r = RunPbdvr({"learn", t.Path("same.csv"), "-o", t.Path("same")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string sel = ReadText(t.Path("same") + "/selection.csv");
  EXPECT_EQ(CountLines(sel), 4);
  EXPECT_EQ(sel.find("nan"), std::string::npos);
  EXPECT_EQ(sel.find(",,"), std::string::npos);
}

TEST_F(LearnCli, RealPlanarDemonstrationsNeedPlanar) {
  // Real planar data: demo,x,y,vx,vy with no z column.
  const std::string real =
      std::string(PBDVR_SOURCE_DIR) + "/datasets/kinesthetic-3d/2D_multi-behavior.csv";
  ASSERT_TRUE(Exists(real)) << real;
  TempDir t;
  const auto refused = RunPbdvr({"demos", real, "-o", t.Path("d.csv")});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("--planar"), std::string::npos) << refused.err;
  EXPECT_FALSE(Exists(t.Path("d.csv")));
  const auto r = RunPbdvr({"demos", real, "--planar", "-o", t.Path("d.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string demos = ReadText(t.Path("d.csv"));
  EXPECT_EQ(demos.rfind("demo,t,x,y,z\n", 0), 0u);
  EXPECT_NE(demos.find(",0\n"), std::string::npos);  // z = 0
  const auto c =
      RunPbdvr({"cluster", real, "--planar", "--num-clusters", "2", "-o", t.Path("c.csv")});
  ASSERT_EQ(c.exit_code, 0) << c.err;
}

TEST_F(LearnCli, RealKinestheticDemonstrations) {
  // Real data: unequal lengths (484-663 samples), ~100 Hz, no t column, extra vx,vy,vz.
  const std::string real =
      std::string(PBDVR_SOURCE_DIR) + "/datasets/kinesthetic-3d/3D-pick-box.csv";
  ASSERT_TRUE(Exists(real)) << real;
  TempDir t;
  const auto r = RunPbdvr({"learn", real, "--rate-hz", "97", "-o", t.Path("real")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Exists(t.Path("real") + "/summary.json"));
  EXPECT_TRUE(Exists(t.Path("real") + "/trajectory_1.json"));
  const auto dtw = RunPbdvr({"cluster", real, "--distance.metric", "dtw", "-o", t.Path("c.csv")});
  ASSERT_EQ(dtw.exit_code, 0) << dtw.err;
}

}  // namespace
}  // namespace pbdvr::testing
