// End-to-end runs of `pbdvr grasp ...` and `pbdvr synth ch5-grasp`.

#include <gtest/gtest.h>

#include <algorithm>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

class GraspCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const auto r = RunPbdvr({"synth", "ch5-grasp", "--seed", "1", "-o", dir_->Path("data")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string Data(const std::string& name) { return dir_->Path("data/" + name); }
  // Expects exit `code`, one line on stderr, and no file at `out`.
  static void ExpectFailure(const std::vector<std::string>& args, int code, const std::string& out,
                            const std::string& needle) {
    const auto r = RunPbdvr(args);
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    if (!out.empty()) {
      EXPECT_FALSE(Exists(out)) << out;
    }
  }
  static TempDir* dir_;
};
TempDir* GraspCli::dir_ = nullptr;

std::string Header() {
  return "subject,trial,label,thumb_rotation,thumb_mcp,thumb_ip,thumb_abduction,index_mcp,"
         "index_pip,index_dip,middle_mcp,middle_pip,middle_dip,middle_index_abduction,ring_mcp,"
         "ring_pip,ring_dip,ring_middle_abduction,pinky_mcp,pinky_pip,pinky_dip,"
         "pinky_ring_abduction,palm_arch,wrist_pitch,wrist_yaw\n";
}

std::string Row(const std::string& label, const std::string& first = "0.5") {
  std::string s = "a,1," + label + "," + first;
  for (int j = 1; j < 22; ++j) s += ",0.3";
  return s + "\n";
}

TEST_F(GraspCli, SynthWritesTheDataSet) {
  for (const char* f : {"training.csv", "postures.csv", "subjects.csv", "model.json", "demo.db"}) {
    EXPECT_TRUE(Exists(Data(f))) << f;
  }
  const std::string postures = ReadText(Data("postures.csv"));
  EXPECT_EQ(postures.rfind("subject,trial,label,thumb_rotation", 0), 0u);
  EXPECT_EQ(std::count(postures.begin(), postures.end(), '\n'), 1 + 12 * 44);
}

TEST_F(GraspCli, TrainClassifyEvaluate) {
  TempDir t;
  auto r = RunPbdvr({"grasp", "train", Data("training.csv"), "--grasp.train_subject", "e1", "-o",
                     t.Path("e1.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("19 joints"), std::string::npos) << r.out;
  r = RunPbdvr({"grasp", "classify", "--train", t.Path("e1.json"), "--test", Data("postures.csv"),
                "--classify.exclude_subjects", "e1,e2", "-o", t.Path("pred.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string pred = ReadText(t.Path("pred.csv"));
  EXPECT_EQ(pred.rfind("subject,trial,label,predicted\n", 0), 0u);
  EXPECT_EQ(std::count(pred.begin(), pred.end(), '\n'), 1 + 10 * 44);
  r = RunPbdvr({"grasp", "evaluate", t.Path("pred.csv"), "-o", t.Path("eval")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f :
       {"confusion.csv", "confusion.md", "confusion.tex", "rates.csv", "rates.md", "rates.tex"}) {
    EXPECT_TRUE(Exists(t.Path(std::string("eval/") + f))) << f;
  }
  const std::string rates = ReadText(t.Path("eval/rates.csv"));
  EXPECT_EQ(rates.rfind("label,trials,correct,rate\n1,40,", 0), 0u) << rates;
  EXPECT_NE(rates.find("\npower,200,"), std::string::npos);
  EXPECT_NE(rates.find("\nprecision,240,"), std::string::npos);
  EXPECT_NE(rates.find("\noverall,440,"), std::string::npos);
  const std::string confusion = ReadText(t.Path("eval/confusion.csv"));
  EXPECT_NE(confusion.find(",1,2,3,4,5,6,7,8,9,10,11\n"), std::string::npos) << confusion;
}

TEST_F(GraspCli, NoHeuristicsAllFeaturesFromTrainingCsv) {
  TempDir t;
  const auto r = RunPbdvr({"grasp", "classify", "--train", Data("training.csv"), "--test",
                           Data("postures.csv"), "--no-heuristics", "--features", "all", "-o",
                           t.Path("p.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("without heuristics"), std::string::npos) << r.out;
  EXPECT_TRUE(Exists(t.Path("p.csv")));
}

TEST_F(GraspCli, MapPosturesAndPregrasp) {
  TempDir t;
  auto r = RunPbdvr({"grasp", "map", Data("training.csv"), "-o", t.Path("db.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(ReadText(t.Path("db.json")).find("\"pbdvr grasp database\""), std::string::npos);
  r = RunPbdvr({"grasp", "postures", Data("demo.db"), "-o", t.Path("demo.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string demo = ReadText(t.Path("demo.csv"));
  EXPECT_NE(demo.find("\ne1,1,10,"), std::string::npos) << demo.substr(0, 300);
  EXPECT_NE(demo.find("\ne1,2,7,"), std::string::npos);
  r = RunPbdvr({"grasp", "pregrasp", Data("demo.db"), "--pregrasp.database", t.Path("db.json"),
                "-o", t.Path("plan.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string plan = ReadText(t.Path("plan.json"));
  EXPECT_NE(plan.find("\"preshape_rad\""), std::string::npos);
  EXPECT_NE(plan.find("\"source\": \"database\""), std::string::npos);
  EXPECT_TRUE(Exists(t.Path("plan.csv")));
  ExpectFailure(
      {"grasp", "pregrasp", Data("demo.db"), "--pregrasp.grasp", "3", "-o", t.Path("bad.json")}, 1,
      t.Path("bad.json"), "2 grasp event(s)");
  EXPECT_FALSE(Exists(t.Path("bad.csv")));
}

TEST_F(GraspCli, BadInputIsOneLineAndNoOutput) {
  TempDir t;
  const std::string out = t.Path("out.csv");
  WriteText(t.Path("unknown.csv"), Header() + Row("grip"));
  ExpectFailure({"grasp", "classify", "--train", Data("training.csv"), "--test",
                 t.Path("unknown.csv"), "-o", out},
                1, out, "unknown grasp label 'grip'");
  WriteText(t.Path("nan.csv"), Header() + Row("3", "nan"));
  ExpectFailure({"grasp", "classify", "--train", Data("training.csv"), "--test", t.Path("nan.csv"),
                 "-o", out},
                1, out, "thumb_rotation");
  std::string h = Header();
  h.replace(h.find(",wrist_yaw"), 10, "");
  std::string row = Row("3");
  row.erase(row.rfind(','));
  WriteText(t.Path("missing.csv"), h + row + "\n");
  ExpectFailure({"grasp", "train", t.Path("missing.csv"), "-o", t.Path("m.json")}, 1,
                t.Path("m.json"), "missing joint column(s): wrist_yaw");
  // Angles that only degrees explain (a training set may hold any subset of the classes).
  WriteText(t.Path("few.csv"), Header() + Row("3") + Row("4", "45"));
  ExpectFailure({"grasp", "train", t.Path("few.csv"), "-o", t.Path("m.json")}, 1, t.Path("m.json"),
                "few.csv:3: field 'thumb_rotation': 45 is no joint angle");
  WriteText(t.Path("empty.csv"), "");
  ExpectFailure({"grasp", "train", t.Path("empty.csv"), "-o", t.Path("m.json")}, 1,
                t.Path("m.json"), "empty.csv");
  WriteText(t.Path("pred.csv"), "subject,trial,label,predicted\na,1,3,12\n");
  ExpectFailure({"grasp", "evaluate", t.Path("pred.csv"), "-o", t.Path("eval")}, 1, t.Path("eval"),
                "unknown grasp label '12'");
  WriteText(t.Path("bad.json"), "{\"format\": \"pbdvr grasp model\", \"joints\": []}");
  ExpectFailure({"grasp", "classify", "--train", t.Path("bad.json"), "--test", Data("postures.csv"),
                 "-o", out},
                1, out, "bad.json");
  ExpectFailure({"grasp", "classify", "--train", Data("training.csv"), "-o", out}, 2, out,
                "--test");
  ExpectFailure(
      {"grasp", "train", Data("training.csv"), "--grasp.patterns", "some", "-o", t.Path("m.json")},
      2, t.Path("m.json"), "patterns");
  EXPECT_EQ(ListDir(t.dir()).size(), 7u);  // only the inputs written above
}

}  // namespace
}  // namespace pbdvr::testing
