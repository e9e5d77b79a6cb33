// End-to-end tests of `pbdvr hmm train | score | viterbi`.

#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "pbdvr/core/random.h"

namespace pbdvr::testing {
namespace {

// Sequences from a 3-state left-right process in 2-D: levels 0, 5, 10 plus noise.
std::string MakeSequences(int count, int length, uint64_t seed, bool integer = false) {
  Rng rng(seed);
  std::string text = "seq,o1,o2\n";
  for (int k = 0; k < count; ++k) {
    for (int t = 0; t < length; ++t) {
      const int state = (t * 3) / length;
      if (integer) {
        text += "s" + std::to_string(k) + "," + std::to_string(state) + "," +
                std::to_string((state + (rng.Bernoulli(0.2) ? 1 : 0)) % 3) + "\n";
      } else {
        // o2's noise before o1's: GCC's order of the old unsequenced operands.
        const double o2 = -2.0 * state + rng.Normal(0, 0.5);
        const double o1 = 5.0 * state + rng.Normal(0, 0.5);
        text +=
            "s" + std::to_string(k) + "," + std::to_string(o1) + "," + std::to_string(o2) + "\n";
      }
    }
  }
  return text;
}

TEST(HmmCli, TrainScoreViterbi) {
  TempDir dir;
  WriteText(dir.Path("s.csv"), MakeSequences(6, 30, 1));
  RunResult r = RunPbdvr({"hmm", "train", "--sequences", dir.Path("s.csv"), "--states", "3",
                          "--mixtures", "1", "--seed", "4", "-o", dir.Path("m.json"),
                          "--convergence", dir.Path("conv.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3-state leftright"), std::string::npos) << r.out;
  const nlohmann::json m = nlohmann::json::parse(ReadText(dir.Path("m.json")));
  EXPECT_EQ(m["states"], 3);
  EXPECT_EQ(m["mixtures"], 1);
  EXPECT_EQ(m["dim"], 2);
  EXPECT_EQ(m["means"].size(), 3u);
  // Left-right: the state means follow the levels in order.
  EXPECT_NEAR(m["means"][0][0][0].get<double>(), 0.0, 0.5);
  EXPECT_NEAR(m["means"][2][0][0].get<double>(), 10.0, 0.5);
  const std::string conv = ReadText(dir.Path("conv.csv"));
  EXPECT_EQ(conv.rfind("iteration,loglik\n0,", 0), 0u) << conv;

  r = RunPbdvr({"hmm", "score", "--model", dir.Path("m.json"), "--sequences", dir.Path("s.csv"),
                "-o", dir.Path("scores.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string scores = ReadText(dir.Path("scores.csv"));
  EXPECT_EQ(scores.rfind("seq,loglik\ns0,", 0), 0u) << scores;
  EXPECT_EQ(CountLines(scores), 7);

  r = RunPbdvr({"hmm", "viterbi", "--model", dir.Path("m.json"), "--sequences", dir.Path("s.csv"),
                "-o", dir.Path("path.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string path = ReadText(dir.Path("path.csv"));
  EXPECT_EQ(path.rfind("seq,t,state\ns0,0,0\n", 0), 0u) << path.substr(0, 60);
  EXPECT_EQ(CountLines(path), 1 + 6 * 30);
  EXPECT_NE(path.find("s5,29,2\n"), std::string::npos);

  // Same input and seed, same bytes.
  r = RunPbdvr({"hmm", "train", "--sequences", dir.Path("s.csv"), "--states", "3", "--mixtures",
                "1", "--seed", "4", "-o", dir.Path("m2.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadText(dir.Path("m.json")), ReadText(dir.Path("m2.json")));
}

TEST(HmmCli, ScoresAModelWrittenByHand) {
  TempDir dir;
  // One state, one 1-D standard normal: loglik of {0} is -0.5 log(2 pi).
  WriteText(dir.Path("m.json"), R"({"states":1,"mixtures":1,"dim":1,"prior":[1],"transmat":[[1]],)"
                                R"("weights":[[1]],"means":[[[0]]],"variances":[[[1]]]})");
  WriteText(dir.Path("s.csv"), "seq,x\na,0\n");
  RunResult r = RunPbdvr({"hmm", "score", "--model", dir.Path("m.json"), "--sequences",
                          dir.Path("s.csv"), "-o", dir.Path("o.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = ReadText(dir.Path("o.csv"));
  const double ll = std::stod(text.substr(text.find("a,") + 2));
  EXPECT_NEAR(ll, -0.5 * std::log(2 * M_PI), 1e-12);
}

TEST(HmmCli, DiscreteModels) {
  TempDir dir;
  WriteText(dir.Path("s.csv"), MakeSequences(5, 24, 2, true));
  RunResult r = RunPbdvr({"hmm", "train", "--sequences", dir.Path("s.csv"), "--states", "3",
                          "--emission", "discrete", "-o", dir.Path("d.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json m = nlohmann::json::parse(ReadText(dir.Path("d.json")));
  EXPECT_EQ(m["type"], "discrete");
  EXPECT_EQ(m["emissions"].size(), 2u);
  r = RunPbdvr({"hmm", "score", "--model", dir.Path("d.json"), "--sequences", dir.Path("s.csv"),
                "-o", dir.Path("o.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  WriteText(dir.Path("frac.csv"), "seq,a,b\nx,0.5,1\n");
  r = RunPbdvr({"hmm", "score", "--model", dir.Path("d.json"), "--sequences", dir.Path("frac.csv"),
                "-o", dir.Path("f.csv")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not a symbol"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(dir.Path("f.csv")));
}

// A failing command prints one error line, exits 1 and leaves no output behind.
// `args` refused with one line, and nothing new in `dir`.
void ExpectRefusedWritingNothing(const TempDir& dir, const std::vector<std::string>& args,
                                 const std::string& needle, int code = 1) {
  const std::vector<std::string> before = ListDir(dir.dir());
  ExpectOneLineError(RunPbdvr(args), code, needle);
  EXPECT_EQ(ListDir(dir.dir()), before);
}

TEST(HmmCli, BadSequences) {
  TempDir dir;
  auto train = [&](const std::string& file) {
    return std::vector<std::string>{"hmm",      "train", "--sequences", dir.Path(file),
                                    "--states", "3",     "-o",          dir.Path("out.json")};
  };
  WriteText(dir.Path("short.csv"), "seq,o1\na,1\na,2\na,3\nb,1\nb,2\n");
  ExpectRefusedWritingNothing(
      dir, train("short.csv"),
      "short.csv:5: field 'seq': sequence 'b' has 2 frames, fewer than the 3 states");
  WriteText(dir.Path("nan.csv"), "seq,o1\na,1\na,nan\na,3\n");
  ExpectRefusedWritingNothing(dir, train("nan.csv"), "nan.csv:3");
  WriteText(dir.Path("empty.csv"), "");
  ExpectRefusedWritingNothing(dir, train("empty.csv"), "empty.csv");
  WriteText(dir.Path("header.csv"), "seq,o1\n");
  ExpectRefusedWritingNothing(dir, train("header.csv"), "no data rows");
  WriteText(dir.Path("ragged.csv"), "seq,o1,o2\na,1,2\na,3\na,4,5\n");
  ExpectRefusedWritingNothing(dir, train("ragged.csv"), "ragged.csv:3");
  WriteText(dir.Path("split.csv"), "seq,o1\na,1\na,2\na,3\nb,1\nb,2\nb,3\na,4\n");
  ExpectRefusedWritingNothing(dir, train("split.csv"), "not contiguous");
  WriteText(dir.Path("noseq.csv"), "id,o1\na,1\n");
  ExpectRefusedWritingNothing(dir, train("noseq.csv"), "seq");
  ExpectRefusedWritingNothing(dir, train("missing.csv"), "missing.csv");
  WriteText(dir.Path("ok.csv"), MakeSequences(2, 10, 3));
  ExpectRefusedWritingNothing(dir,
                              {"hmm", "train", "--sequences", dir.Path("ok.csv"), "--topology",
                               "circle", "-o", dir.Path("out.json")},
                              "usage error", 2);
  ExpectRefusedWritingNothing(dir,
                              {"hmm", "train", "--sequences", dir.Path("ok.csv"), "--states", "0",
                               "-o", dir.Path("out.json")},
                              "states", 2);
}

TEST(HmmCli, BadModels) {
  TempDir dir;
  WriteText(dir.Path("s.csv"), "seq,x\na,0\na,1\n");
  const std::string good =
      R"({"states":2,"mixtures":1,"dim":1,"prior":[1,0],"transmat":[[0.5,0.5],[0,1]],)"
      R"("weights":[[1],[1]],"means":[[[0]],[[1]]],"variances":[[[1]],[[1]]]})";
  auto score = [&](const std::string& model_text) {
    WriteText(dir.Path("m.json"), model_text);
    return std::vector<std::string>{"hmm",         "score",           "--model", dir.Path("m.json"),
                                    "--sequences", dir.Path("s.csv"), "-o",      dir.Path("o.csv")};
  };
  {
    const RunResult r = RunPbdvr(score(good));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::remove(dir.Path("o.csv").c_str());
  }
  std::string bad = good;
  bad.replace(bad.find("[[0.5,0.5],[0,1]]"), 17, "[[0.5,0.6],[0,1]]");
  ExpectRefusedWritingNothing(dir, score(bad), "'transmat[0]': sums to");
  bad = good;
  bad.replace(bad.find(R"("variances":[[[1]],[[1]]])"), 25, R"("variances":[[[1]],[[0]]])");
  ExpectRefusedWritingNothing(dir, score(bad), "'variances[1][0][0]': must be > 0");
  bad = good;
  bad.replace(bad.find(R"("means":[[[0]],[[1]]])"), 21, R"("means":[[[0]]])");
  ExpectRefusedWritingNothing(dir, score(bad), "'means'");
  ExpectRefusedWritingNothing(dir, score("{\"states\": 2,"), "not valid JSON");
  // Model of dim 1, sequences with two columns.
  WriteText(dir.Path("m.json"), good);
  WriteText(dir.Path("s2.csv"), "seq,x,y\na,0,1\n");
  ExpectRefusedWritingNothing(dir,
                              {"hmm", "viterbi", "--model", dir.Path("m.json"), "--sequences",
                               dir.Path("s2.csv"), "-o", dir.Path("p.csv")},
                              "2 observation columns, but the model expects 1");
}

}  // namespace
}  // namespace pbdvr::testing
