// End-to-end tests of `pbdvr nurbs fit|eval|edit|info` and `pbdvr trajectory`.

#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace pbdvr::testing {
namespace {

// A demonstrations CSV: `demos` noisy-free arcs of `per_demo` samples.
std::string DemoCsv(int demos, int per_demo, double spread = 0.01) {
  std::string s = "demo,t,x,y,z\n";
  for (int d = 0; d < demos; ++d) {
    for (int k = 0; k < per_demo; ++k) {
      const double t = static_cast<double>(k) / (per_demo - 1);
      s += fmt::format("{},{},{},{},{}\n", d + 1, 0.02 * k,
                       0.34 + spread * d * std::sin(3.14159 * t), -0.25 + 0.5 * t,
                       0.025 + 0.15 * std::sin(3.14159 * t));
    }
  }
  return s;
}

// One line on stderr, the exit code, and no output left behind.
void ExpectNothingWritten(const RunResult& r, int code, const TempDir& dir,
                          const std::vector<std::string>& before, const std::string& needle = "") {
  ExpectOneLineError(r, code, needle);
  EXPECT_EQ(ListDir(dir.dir()), before);
}

TEST(NurbsCli, FitEvalEditInfoTrajectory) {
  TempDir dir;
  WriteText(dir.Path("pts.csv"), DemoCsv(3, 30));
  RunResult r = RunPbdvr({"nurbs", "fit", dir.Path("pts.csv"), "--method", "lsq", "--degree", "3",
                          "--control-points", "8", "-o", dir.Path("lsq.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("8 control points"), std::string::npos) << r.out;
  const auto curve = nlohmann::json::parse(ReadText(dir.Path("lsq.json")));
  EXPECT_EQ(curve["degree"], 3);
  EXPECT_EQ(curve["control_points"].size(), 8u);
  EXPECT_EQ(curve["knots"].size(), 12u);

  r = RunPbdvr({"nurbs", "fit", dir.Path("pts.csv"), "--method", "errbound", "--tolerance", "0.02",
                "--order", "arclength", "-o", dir.Path("eb.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("max error"), std::string::npos);

  r = RunPbdvr({"nurbs", "eval", dir.Path("lsq.json"), "--samples", "11", "--derivatives", "2",
                "-o", dir.Path("ev.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string ev = ReadText(dir.Path("ev.csv"));
  EXPECT_EQ(ev.substr(0, ev.find('\n')), "u,x,y,z,d1x,d1y,d1z,d2x,d2y,d2z");
  EXPECT_EQ(CountLines(ev), 12);
  EXPECT_EQ(ev.substr(ev.find('\n') + 1, 2), "0,");
  EXPECT_NE(ev.find("\n1,"), std::string::npos);  // the last parameter is exactly 1

  WriteText(dir.Path("u.csv"), "u\n0\n0.25\n1\n");
  r = RunPbdvr({"nurbs", "eval", dir.Path("lsq.json"), "--params", dir.Path("u.csv"), "-o",
                dir.Path("ev2.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(CountLines(ReadText(dir.Path("ev2.csv"))), 4);

  r = RunPbdvr({"nurbs", "edit", dir.Path("lsq.json"), "--move", "3", "0", "0", "0.05", "-o",
                dir.Path("edited.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto edited = nlohmann::json::parse(ReadText(dir.Path("edited.json")));
  for (int i = 0; i < 8; ++i) {
    if (i == 3) {
      EXPECT_NEAR(edited["control_points"][i][2].get<double>(),
                  curve["control_points"][i][2].get<double>() + 0.05, 1e-12);
    } else {
      EXPECT_EQ(edited["control_points"][i], curve["control_points"][i]);
    }
  }

  // --move is repeatable: two control points in one edit.
  r = RunPbdvr({"nurbs", "edit", dir.Path("lsq.json"), "--move", "3", "0", "0", "0.05", "--move",
                "4", "0.01", "0", "0", "-o", dir.Path("edited2.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto edited2 = nlohmann::json::parse(ReadText(dir.Path("edited2.json")));
  EXPECT_EQ(edited2["control_points"][3], edited["control_points"][3]);
  EXPECT_NEAR(edited2["control_points"][4][0].get<double>(),
              curve["control_points"][4][0].get<double>() + 0.01, 1e-12);

  r = RunPbdvr({"nurbs", "info", dir.Path("lsq.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("degree            3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("control points    8"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("largest curvature"), std::string::npos) << r.out;

  r = RunPbdvr({"trajectory", dir.Path("lsq.json"), "--speed", "0.1", "--max-accel", "0.5",
                "--demos", dir.Path("pts.csv"), "-o", dir.Path("traj.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto traj = nlohmann::json::parse(ReadText(dir.Path("traj.json")));
  EXPECT_EQ(traj["frame"], "world");
  EXPECT_TRUE(traj["max_deviation_m"].is_number());
  EXPECT_LT(traj["max_deviation_m"].get<double>(), 0.02);
  const std::string csv = ReadText(dir.Path("traj.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,x,y,z,vx,vy,vz");
  EXPECT_EQ(CountLines(csv), static_cast<int>(traj["waypoints"].size()) + 1);
  EXPECT_DOUBLE_EQ(traj["waypoints"].back()["t"].get<double>(), traj["duration_s"].get<double>());
}

TEST(NurbsCli, TrajectoryWithARobotCarriesItsJointTrajectory) {
  TempDir dir;
  WriteText(dir.Path("pts.csv"), DemoCsv(1, 40, 0.0));
  ASSERT_EQ(RunPbdvr({"nurbs", "fit", dir.Path("pts.csv"), "--method", "lsq", "--control-points",
                      "8", "-o", dir.Path("c.json")})
                .exit_code,
            0);
  auto r = RunPbdvr(
      {"trajectory", dir.Path("c.json"), "--robot", "puma560", "-o", dir.Path("traj.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto traj = nlohmann::json::parse(ReadText(dir.Path("traj.json")));
  ASSERT_TRUE(traj.contains("robot"));
  EXPECT_EQ(traj["robot"]["robot"], "puma560");
  EXPECT_TRUE(traj["robot"]["passed"].get<bool>());
  EXPECT_EQ(traj["robot"]["q"].size(), traj["waypoints"].size());
  EXPECT_EQ(traj["robot"]["q"][0].size(), 6u);
  const std::string joints = ReadText(dir.Path("traj_joints.csv"));
  EXPECT_EQ(joints.substr(0, joints.find('\n')), "t,waist,shoulder,elbow,wrist1,wrist2,flange");
  EXPECT_EQ(CountLines(joints), static_cast<int>(traj["waypoints"].size()) + 1);

  // Out of reach: the files are written with the failing verdict, and the exit status says so.
  r = RunPbdvr({"trajectory", dir.Path("c.json"), "--robot", "puma560", "--simulate.base_x_m", "3",
                "-o", dir.Path("far.json")});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot follow"), std::string::npos) << r.err;
  const auto far = nlohmann::json::parse(ReadText(dir.Path("far.json")));
  EXPECT_FALSE(far["robot"]["passed"].get<bool>());

  const auto before = ListDir(dir.dir());
  ExpectNothingWritten(
      RunPbdvr({"trajectory", dir.Path("c.json"), "--robot", "r2d2", "-o", dir.Path("x.json")}), 2,
      dir, before, "unknown robot");
  ExpectNothingWritten(RunPbdvr({"trajectory", dir.Path("c.json"), "--scene", dir.Path("s.json"),
                                 "-o", dir.Path("x.json")}),
                       2, dir, before, "--robot");
}

TEST(NurbsCli, IdenticalDemonstrationsFitLikeOne) {
  TempDir dir;
  std::string two = DemoCsv(1, 25);
  std::string body = two.substr(two.find('\n') + 1);
  for (size_t p = 0; (p = body.find("\n1,", p)) != std::string::npos;) body.replace(p + 1, 1, "2");
  if (body.rfind("1,", 0) == 0) body[0] = '2';
  WriteText(dir.Path("pts.csv"), two + body);
  const RunResult r =
      RunPbdvr({"nurbs", "fit", dir.Path("pts.csv"), "--method", "lsq", "--control-points", "6",
                "--order", "arclength", "-o", dir.Path("c.json")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 demos"), std::string::npos) << r.out;
}

TEST(NurbsCli, BadInputFailsCleanly) {
  TempDir dir;
  WriteText(dir.Path("ok.csv"), DemoCsv(2, 20));
  WriteText(dir.Path("empty.csv"), "");
  WriteText(dir.Path("nan.csv"), "demo,t,x,y,z\n1,0,0,0,0\n1,0.1,nan,0,0\n1,0.2,1,1,1\n");
  WriteText(dir.Path("truncated.csv"), "demo,t,x,y,z\n1,0,0,0,0\n1,0.1,0.5,0\n");
  WriteText(dir.Path("nocol.csv"), "demo,t,x,y\n1,0,0,0\n1,0.1,1,1\n");
  WriteText(dir.Path("one.csv"), "demo,t,x,y,z\n1,0,0,0,0\n");
  WriteText(dir.Path("unsorted.csv"), "demo,t,x,y,z\n1,0,0,0,0\n1,0.2,1,0,0\n1,0.1,2,0,0\n");
  WriteText(dir.Path("same.csv"),
            "demo,t,x,y,z\n1,0,1,1,1\n1,0.1,1,1,1\n1,0.2,1,1,1\n"
            "1,0.3,1,1,1\n1,0.4,1,1,1\n");
  WriteText(dir.Path("bad.json"), "{\"degree\": 3, \"knots\": [0, 0,");
  WriteText(dir.Path("badknots.json"),
            R"({"degree": 1, "knots": [0, 1, 0, 1], "control_points": [[0,0,0],[1,0,0]]})");
  const auto before = ListDir(dir.dir());
  auto fit = [&](const std::string& in, std::vector<std::string> extra) {
    std::vector<std::string> a = {"nurbs", "fit", dir.Path(in)};
    a.insert(a.end(), extra.begin(), extra.end());
    a.push_back("-o");
    a.push_back(dir.Path("out.json"));
    return RunPbdvr(a);
  };
  const std::vector<std::string> lsq = {"--method", "lsq", "--control-points", "5"};
  ExpectNothingWritten(fit("missing.csv", lsq), 1, dir, before, "missing.csv");
  ExpectNothingWritten(fit("empty.csv", lsq), 1, dir, before, "empty.csv");
  ExpectNothingWritten(fit("nan.csv", lsq), 1, dir, before, "nan.csv");
  ExpectNothingWritten(fit("truncated.csv", lsq), 1, dir, before, "truncated.csv");
  ExpectNothingWritten(fit("nocol.csv", lsq), 1, dir, before, "z");
  ExpectNothingWritten(fit("one.csv", lsq), 1, dir, before, "one.csv");
  ExpectNothingWritten(fit("unsorted.csv", lsq), 1, dir, before, "unsorted.csv");
  ExpectNothingWritten(fit("same.csv", lsq), 1, dir, before, "coincide");
  ExpectNothingWritten(fit("ok.csv", {"--method", "lsq", "--control-points", "50"}), 1, dir, before,
                       "fewer");
  ExpectNothingWritten(fit("ok.csv", {"--method", "errbound", "--tolerance", "0"}), 2, dir, before);
  ExpectNothingWritten(fit("ok.csv", {"--method", "errbound", "--tolerance", "-0.1"}), 2, dir,
                       before);
  ExpectNothingWritten(fit("ok.csv", {"--method", "lsq"}), 2, dir, before, "control-points");
  ExpectNothingWritten(fit("ok.csv", {"--method", "spline"}), 2, dir, before);

  ExpectNothingWritten(
      RunPbdvr({"nurbs", "eval", dir.Path("bad.json"), "--samples", "5", "-o", dir.Path("o.csv")}),
      1, dir, before, "bad.json");
  ExpectNothingWritten(RunPbdvr({"nurbs", "eval", dir.Path("badknots.json"), "--samples", "5", "-o",
                                 dir.Path("o.csv")}),
                       1, dir, before, "badknots.json");
  ExpectNothingWritten(RunPbdvr({"nurbs", "info", dir.Path("missing.json")}), 1, dir, before);

  // A valid curve for the remaining checks (removed again before comparing listings).
  ASSERT_EQ(fit("ok.csv", lsq).exit_code, 0);
  const auto with_curve = ListDir(dir.dir());
  ExpectNothingWritten(
      RunPbdvr({"nurbs", "eval", dir.Path("out.json"), "--samples", "1", "-o", dir.Path("o.csv")}),
      2, dir, with_curve);
  WriteText(dir.Path("u.csv"), "u\n0.5\n1.5\n");
  const auto with_u = ListDir(dir.dir());
  ExpectNothingWritten(RunPbdvr({"nurbs", "eval", dir.Path("out.json"), "--params",
                                 dir.Path("u.csv"), "-o", dir.Path("o.csv")}),
                       1, dir, with_u, "u.csv:3");
  ExpectNothingWritten(RunPbdvr({"nurbs", "edit", dir.Path("out.json"), "--move", "5", "0", "0",
                                 "0", "-o", dir.Path("e.json")}),
                       1, dir, with_u, "control point 5");
  ExpectNothingWritten(RunPbdvr({"nurbs", "edit", dir.Path("out.json"), "--move", "x", "0", "0",
                                 "0", "-o", dir.Path("e.json")}),
                       2, dir, with_u);
  ExpectNothingWritten(
      RunPbdvr({"trajectory", dir.Path("out.json"), "--speed", "0", "-o", dir.Path("t.json")}), 2,
      dir, with_u);
  ExpectNothingWritten(RunPbdvr({"trajectory", dir.Path("out.json"), "--demos", dir.Path("nan.csv"),
                                 "-o", dir.Path("t.json")}),
                       1, dir, with_u, "nan.csv");
}

}  // namespace
}  // namespace pbdvr::testing
