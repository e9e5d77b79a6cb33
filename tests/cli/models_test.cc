// End-to-end tests of `pbdvr robot-model`: arms, URDF, compositions, and clean failures.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

// One line on stderr, the exit code, and no output left behind.
void ExpectModelRefused(const RunResult& r, int code, const TempDir& dir,
                        const std::string& needle) {
  ExpectOneLineError(r, code, needle);
  EXPECT_TRUE(ListDir(dir.dir()).empty() ||
              (ListDir(dir.dir()).size() == 1 && Exists(dir.Path("bad.urdf"))))
      << "output left behind";
}

std::vector<double> Vec(const nlohmann::json& j) { return j.get<std::vector<double>>(); }

TEST(ModelsCli, PumaWithBarrettAtZeroIsTheHandComputedPose) {
  TempDir dir;
  const auto r =
      RunPbdvr({"robot-model", "puma560+barrett", "--q", "0,0,0,0,0,0", "-o", dir.Path("m.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(CountLines(r.out), 1) << r.out;
  EXPECT_NE(r.out.find("puma560+barrett"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(ReadText(dir.Path("m.json")));
  EXPECT_EQ(j["dof"], 6);
  // Corke's Puma at q = 0: flange at (a2 + a3, -d3, 0.6718 + d4), base orientation; the
  // Barrett TCP is 0.13 m further along the flange z (= world z).
  const auto t = Vec(j["base_from_tool"]["t"]);
  EXPECT_NEAR(t[0], 0.4318 + 0.0203, 1e-9);
  EXPECT_NEAR(t[1], -0.15005, 1e-9);
  EXPECT_NEAR(t[2], 0.6718 + 0.4318 + 0.13, 1e-9);
  EXPECT_EQ(j["gripper"]["fingertips"].size(), 3u);
  EXPECT_NEAR(j["gripper"]["max_opening_m"].get<double>(), 0.3163, 1e-3);
  // Palm and the 9 finger links follow the arm's links.
  int gripper_parts = 0;
  for (const auto& c : j["capsules"]) {
    const std::string part = c["part"];
    if (part == "palm" || part.rfind("finger", 0) == 0) ++gripper_parts;
  }
  EXPECT_EQ(gripper_parts, 1 + 9);
}

TEST(ModelsCli, UrdfAndDhPumaAgree) {
  TempDir dir;
  const std::string urdf = std::string(PBDVR_SOURCE_DIR) + "/datasets/robots/puma560.urdf";
  ASSERT_EQ(RunPbdvr({"robot-model", urdf, "--q", "10,20,-30,40,-50,60", "-o", dir.Path("u.json")})
                .exit_code,
            0);
  ASSERT_EQ(
      RunPbdvr({"robot-model", "puma560", "--q", "10,20,-30,40,-50,60", "-o", dir.Path("d.json")})
          .exit_code,
      0);
  const auto u = nlohmann::json::parse(ReadText(dir.Path("u.json")));
  const auto d = nlohmann::json::parse(ReadText(dir.Path("d.json")));
  const auto tu = Vec(u["base_from_tool"]["t"]), td = Vec(d["base_from_tool"]["t"]);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(tu[i], td[i], 1e-9);
  // A shorter chain with --urdf.tip.
  const auto r = RunPbdvr({"robot-model", urdf, "--urdf.tip", "link3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3 joints"), std::string::npos) << r.out;
}

TEST(ModelsCli, BadInputIsOneLineAndNoOutput) {
  TempDir dir;
  const std::string out = dir.Path("m.json");
  ExpectModelRefused(RunPbdvr({"robot-model", "r2d2", "-o", out}), 2, dir, "unknown robot");
  ExpectModelRefused(RunPbdvr({"robot-model", "puma560+claw", "-o", out}), 2, dir,
                     "unknown gripper");
  ExpectModelRefused(RunPbdvr({"robot-model", "puma560", "--q", "1,2", "-o", out}), 2, dir,
                     "6 joints");
  ExpectModelRefused(RunPbdvr({"robot-model", "puma560", "--q", "0,0,0,0,0,nan", "-o", out}), 1,
                     dir, "not finite");
  ExpectModelRefused(RunPbdvr({"robot-model", "puma560", "--q", "0,0,0,0,0,300", "-o", out}), 1,
                     dir, "outside its limits");
  ExpectModelRefused(RunPbdvr({"robot-model", "puma560+barrett", "--closure", "2", "-o", out}), 1,
                     dir, "closure");
  ExpectModelRefused(RunPbdvr({"robot-model", "puma560+barrett", "--spread-deg", "-10", "-o", out}),
                     1, dir, "spread");
  WriteText(dir.Path("bad.urdf"), "<robot name='x'><link name='a'>");
  ExpectModelRefused(RunPbdvr({"robot-model", dir.Path("bad.urdf"), "-o", out}), 1, dir,
                     dir.Path("bad.urdf"));
  const std::string urdf = std::string(PBDVR_SOURCE_DIR) + "/datasets/robots/puma560.urdf";
  ExpectModelRefused(RunPbdvr({"robot-model", urdf, "--urdf.tip", "hand", "-o", out}), 1, dir,
                     "unknown tip link 'hand'");
  // A URDF with a single link has no chain.
  WriteText(dir.Path("bad.urdf"), "<robot name='x'><link name='a'/></robot>");
  ExpectModelRefused(RunPbdvr({"robot-model", dir.Path("bad.urdf"), "-o", out}), 1, dir,
                     "no chain");
}

}  // namespace
}  // namespace pbdvr::testing
