// End-to-end: pbdvr mobile plan on the bundled two-room map, and bad inputs (one line on
// stderr, exit 1 or 2, no plan left behind).

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

const char* kApproach = "x,y\n1.0,3.0\n3.0,2.6\n4.4,2.0\n5.6,2.0\n7.0,2.2\n8.2,2.2\n";
const char* kRelease = "x,y\n7.5,1.9\n6.0,2.0\n4.3,2.0\n2.8,1.6\n1.8,1.5\n";

struct Case {
  TempDir d;
  Case() {
    WriteText(d.Path("a.csv"), kApproach);
    WriteText(d.Path("r.csv"), kRelease);
  }
  RunResult Plan(const std::string& via, const std::string& object,
                 std::vector<std::string> extra = {}, const std::string& map = "two_rooms") {
    std::vector<std::string> args = {"mobile", "plan",     "--map", map,  "--via",
                                     via,      "--object", object,  "-o", d.Path("plan.json")};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunPbdvr(args);
  }
};

TEST(MobileCli, WorkedExamplePasses) {
  Case c;
  const auto r = c.Plan(c.d.Path("a.csv"), "blue_cube",
                        {"--release-via", c.d.Path("r.csv"), "--release-table", "table_a1"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_EQ(CountLines(r.out), 1);
  EXPECT_NE(r.out.find("pass"), std::string::npos);
  const std::string plan = ReadText(c.d.Path("plan.json"));
  EXPECT_NE(plan.find("\"passed\": true"), std::string::npos);
  EXPECT_NE(plan.find("release of the grasped object"), std::string::npos);
  EXPECT_NE(plan.find("\"base_poses\""), std::string::npos);
  // Same input and seed: the same bytes.
  const std::string first = plan;
  ASSERT_EQ(c.Plan(c.d.Path("a.csv"), "blue_cube",
                   {"--release-via", c.d.Path("r.csv"), "--release-region", "release_zone"})
                .exit_code,
            0);
  const std::string second = ReadText(c.d.Path("plan.json"));
  EXPECT_EQ(first.substr(0, first.find("\"command\"")),
            second.substr(0, second.find("\"command\"")));
}

// The command failed with one line on stderr containing `fragment` and wrote no plan.
void ExpectError(Case& c, const RunResult& r, int code, const std::string& fragment) {
  EXPECT_EQ(r.exit_code, code) << r.err << r.out;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(c.d.Path("plan.json")));
  for (const auto& f : ListDir(c.d.dir())) EXPECT_EQ(f.find("plan"), std::string::npos) << f;
}

TEST(MobileCli, BadInputs) {
  Case c;
  ExpectError(c, c.Plan(c.d.Path("a.csv"), "blue_cube", {}, c.d.Path("missing.json")), 1,
              "missing.json");
  WriteText(c.d.Path("junk.json"), "{\"walls\": [");
  ExpectError(c, c.Plan(c.d.Path("a.csv"), "blue_cube", {}, c.d.Path("junk.json")), 1,
              "not valid JSON");
  WriteText(c.d.Path("nowall.json"), "{\"walls\": [{\"polygon\": [[0,0],[1,0]]}]}");
  ExpectError(c, c.Plan(c.d.Path("a.csv"), "blue_cube", {}, c.d.Path("nowall.json")), 1,
              "walls[0].polygon: needs at least 3 vertices");
  WriteText(c.d.Path("one.csv"), "x,y\n1.0,3.0\n");
  ExpectError(c, c.Plan(c.d.Path("one.csv"), "blue_cube"), 1, "needs at least 2 via points");
  WriteText(c.d.Path("nan.csv"), "x,y\n1.0,3.0\nnan,2.0\n");
  ExpectError(c, c.Plan(c.d.Path("nan.csv"), "blue_cube"), 1, "nan.csv:3");
  WriteText(c.d.Path("cols.csv"), "a,b\n1.0,3.0\n2.0,2.0\n");
  ExpectError(c, c.Plan(c.d.Path("cols.csv"), "blue_cube"), 1, "'x'");
  ExpectError(c, c.Plan(c.d.Path("a.csv"), "green_ball"), 1, "unknown object 'green_ball'");
  WriteText(c.d.Path("wall.csv"), "x,y\n1.0,3.0\n3.0,2.6\n5.0,1.0\n8.2,2.2\n");
  ExpectError(c, c.Plan(c.d.Path("wall.csv"), "blue_cube"), 1, "via point 3 (5, 1)");
  ExpectError(c, c.Plan(c.d.Path("a.csv"), "blue_cube", {"--release-via", c.d.Path("r.csv")}), 2,
              "--release-via needs");
  ExpectError(c,
              c.Plan(c.d.Path("a.csv"), "blue_cube",
                     {"--release-via", c.d.Path("r.csv"), "--release-table", "altar"}),
              1, "unknown table 'altar'");
  ExpectError(c, c.Plan(c.d.Path("a.csv"), "blue_cube", {"--mobile.speed_m_s", "3"}), 2,
              "exceeds the nomad200 maximum");
  // The speed's old name, as a flag or a [mobile] key of a config file, names the new one.
  ExpectError(c, c.Plan(c.d.Path("a.csv"), "blue_cube", {"--mobile.speed_mps", "0.2"}), 2,
              "--mobile.speed_mps was renamed --mobile.speed_m_s");
  WriteText(c.d.Path("old.toml"), "[mobile]\nspeed_mps = 0.2\n");
  ExpectError(c, c.Plan(c.d.Path("a.csv"), "blue_cube", {"--config", c.d.Path("old.toml")}), 1,
              "[mobile] 'speed_mps' was renamed 'speed_m_s'");
  ExpectError(c, c.Plan(c.d.Path("a.csv"), "blue_cube", {"--mobile.turn_rate_radps", "0.5"}), 2,
              "--mobile.turn_rate_radps was renamed --mobile.turn_rate_rad_s");
  WriteText(c.d.Path("old_turn.toml"), "[mobile]\nturn_rate_radps = 0.5\n");
  ExpectError(c, c.Plan(c.d.Path("a.csv"), "blue_cube", {"--config", c.d.Path("old_turn.toml")}), 1,
              "[mobile] 'turn_rate_radps' was renamed 'turn_rate_rad_s'");
}

TEST(MobileCli, UnreachableObjectNamesStep6) {
  Case c;
  WriteText(c.d.Path("big.json"),
            R"({"walls": [{"name": "w", "polygon": [[-0.1,-0.1],[9,-0.1],[9,0],[-0.1,0]]}],
                "tables": [{"name": "big", "height_m": 0.72, "polygon": [[3,1],[7,1],[7,5],[3,5]],
                            "objects": [{"name": "cube", "position": [5, 3]}]}]})");
  WriteText(c.d.Path("v.csv"), "x,y\n1.0,0.5\n2.0,0.5\n");
  ExpectError(c, c.Plan(c.d.Path("v.csv"), "cube", {}, c.d.Path("big.json")), 1,
              "fail at step 6 (robot arm motion towards the object)");
  // With --write-failed the verdicts are written, and the exit code is still 1.
  const auto r = c.Plan(c.d.Path("v.csv"), "cube", {"--write-failed"}, c.d.Path("big.json"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("step 6"), std::string::npos) << r.out;
  EXPECT_NE(ReadText(c.d.Path("plan.json")).find("\"failed_step\": 6"), std::string::npos);
}

}  // namespace
}  // namespace pbdvr::testing

namespace pbdvr::testing {
namespace {

TEST(MobileCli, SynthCh3MobileIsDeterministicAndPlans) {
  TempDir d;
  ASSERT_EQ(RunPbdvr({"synth", "ch3-mobile", "--seed", "3", "-o", d.Path("a")}).exit_code, 0);
  ASSERT_EQ(RunPbdvr({"synth", "ch3-mobile", "--seed", "3", "-o", d.Path("b")}).exit_code, 0);
  ASSERT_EQ(RunPbdvr({"synth", "ch3-mobile", "--seed", "4", "-o", d.Path("c")}).exit_code, 0);
  EXPECT_EQ(ListDir(d.Path("a")), (std::vector<std::string>{"approach_via.csv", "demo.session",
                                                            "release_via.csv", "task.json"}));
  for (const char* f : {"approach_via.csv", "release_via.csv", "task.json", "demo.session"}) {
    EXPECT_EQ(ReadText(d.Path("a/") + f), ReadText(d.Path("b/") + f)) << f;
  }
  EXPECT_NE(ReadText(d.Path("a/release_via.csv")), ReadText(d.Path("c/release_via.csv")));
  // The clicks plan: the release path collides with the dividing wall and is replanned.
  const auto r =
      RunPbdvr({"mobile", "plan", "--map", "two_rooms", "--via", d.Path("a/approach_via.csv"),
                "--object", "blue_cube", "--release-via", d.Path("a/release_via.csv"),
                "--release-region", "release_zone", "-o", d.Path("plan.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const std::string plan = ReadText(d.Path("plan.json"));
  const size_t release = plan.find("\"name\": \"release\"");
  ASSERT_NE(release, std::string::npos);
  EXPECT_NE(plan.find("\"from_m\"", release), std::string::npos);  // a replanned section
  // An existing output folder is not overwritten.
  const auto again = RunPbdvr({"synth", "ch3-mobile", "-o", d.Path("a")});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("exists"), std::string::npos) << again.err;
}

}  // namespace
}  // namespace pbdvr::testing
