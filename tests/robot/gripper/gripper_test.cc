// Gripper kinematics against hand-computed fingertip positions.
#include "pbdvr/robot/gripper/gripper.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "testing/temp_dir.h"

namespace pbdvr::robot {
namespace {

constexpr double kDeg = M_PI / 180;

TEST(Gripper, ParallelJawTipsAndOpening) {
  const Gripper g = LoadGripper("parallel_jaw");
  EXPECT_EQ(g.kind, "parallel_jaw");
  auto tips = FingerTips(g, 0.0, 0.0);
  ASSERT_EQ(tips.size(), 2u);
  // Jaw bases 0.04 m above the flange, jaws 0.06 m long, 0.04 m out when open.
  EXPECT_TRUE(tips[0].isApprox(Eigen::Vector3d(0.04, 0, 0.10), 1e-12)) << tips[0].transpose();
  EXPECT_TRUE(tips[1].isApprox(Eigen::Vector3d(-0.04, 0, 0.10), 1e-12)) << tips[1].transpose();
  EXPECT_NEAR(g.max_opening_m, 0.08, 1e-12);
  tips = FingerTips(g, 1.0, 0.0);
  EXPECT_TRUE(tips[0].isApprox(Eigen::Vector3d(0.01, 0, 0.10), 1e-12));
  // Half closed: linear in closure.
  tips = FingerTips(g, 0.5, 0.0);
  EXPECT_NEAR(tips[0].x(), 0.025, 1e-12);
  EXPECT_NEAR(FingertipSpan(g, 1.0, 0.0), 0.02, 1e-12);
  // Closure outside [0, 1] is clamped, NaN refused.
  EXPECT_TRUE(FingerTips(g, 2.0, 0.0)[0].isApprox(FingerTips(g, 1.0, 0.0)[0]));
  EXPECT_THROW(FingerTips(g, std::nan(""), 0.0), Error);
}

// Finger tip of a Barrett finger whose base heads along `heading` (world angle about z) from
// `base`, proximal angle p, distal bend d (relative), in the flange frame.
Eigen::Vector3d BarrettTip(Eigen::Vector3d base, double heading, double p, double d) {
  const Eigen::Vector3d out(std::cos(heading), std::sin(heading), 0);
  const double r = 0.05 + 0.07 * std::cos(p) + 0.05 * std::cos(p + d);
  const double z = 0.07 * std::sin(p) + 0.05 * std::sin(p + d);
  return base + r * out + Eigen::Vector3d(0, 0, z);
}

TEST(Gripper, BarrettMatchesHandComputedTips) {
  const Gripper g = LoadGripper("barrett");
  ASSERT_EQ(g.fingers.size(), 3u);
  const Eigen::Vector3d b1(-0.025, 0, 0.084), b2(0.025, 0, 0.084), b3(0, 0, 0.084);
  // Open at spread 0: F1 and F2 side by side heading -y, the thumb F3 heading +y; proximal
  // links flat, distal links bent 42 deg.
  auto tips = FingerTips(g, 0.0, 0.0);
  EXPECT_TRUE(tips[0].isApprox(BarrettTip(b1, -M_PI / 2, 0, 42 * kDeg), 1e-12))
      << tips[0].transpose();
  EXPECT_TRUE(tips[1].isApprox(BarrettTip(b2, -M_PI / 2, 0, 42 * kDeg), 1e-12));
  EXPECT_TRUE(tips[2].isApprox(BarrettTip(b3, M_PI / 2, 0, 42 * kDeg), 1e-12));
  // Closed: proximal 140 deg, distal 42 + 48 deg.
  tips = FingerTips(g, 1.0, 0.0);
  EXPECT_TRUE(tips[2].isApprox(BarrettTip(b3, M_PI / 2, 140 * kDeg, 90 * kDeg), 1e-12));
  // Half closed: the coupled distal joint has moved a third of the proximal's motion (24/70).
  tips = FingerTips(g, 0.5, 0.0);
  EXPECT_TRUE(tips[0].isApprox(BarrettTip(b1, -M_PI / 2, 70 * kDeg, 66 * kDeg), 1e-12));
  // Spread 90 deg: F1 turns to -x, F2 to +x, opposing each other; the thumb does not move.
  tips = FingerTips(g, 0.0, M_PI / 2);
  EXPECT_TRUE(tips[0].isApprox(BarrettTip(b1, M_PI, 0, 42 * kDeg), 1e-12)) << tips[0].transpose();
  EXPECT_TRUE(tips[1].isApprox(BarrettTip(b2, 0, 0, 42 * kDeg), 1e-12)) << tips[1].transpose();
  EXPECT_TRUE(tips[2].isApprox(BarrettTip(b3, M_PI / 2, 0, 42 * kDeg), 1e-12));
  // Spread is clamped to 0..180 deg.
  EXPECT_TRUE(FingerTips(g, 0.0, 4.0)[0].isApprox(FingerTips(g, 0.0, M_PI)[0], 1e-12));
}

TEST(Gripper, BarrettFingersCloseIndependently) {
  const Gripper g = LoadGripper("barrett");
  const Eigen::Vector3d b1(-0.025, 0, 0.084), b3(0, 0, 0.084);
  // F1 half closed, F2 open, the thumb fully closed.
  const auto points = FingerPoints(g, std::vector<double>{0.5, 0.0, 1.0}, 0.0);
  EXPECT_TRUE(points[0].back().isApprox(BarrettTip(b1, -M_PI / 2, 70 * kDeg, 66 * kDeg), 1e-12));
  EXPECT_TRUE(points[1].back().isApprox(FingerTips(g, 0.0, 0.0)[1], 1e-12));
  EXPECT_TRUE(points[2].back().isApprox(BarrettTip(b3, M_PI / 2, 140 * kDeg, 90 * kDeg), 1e-12));
  EXPECT_THROW(FingerPoints(g, std::vector<double>{0.5, 0.5}, 0.0), Error);
}

TEST(Gripper, BarrettMaxOpeningIsTheCircleThroughTheOpenTips) {
  const Gripper g = LoadGripper("barrett");
  // Open tips projected: (-0.025, -R), (0.025, -R), (0, R) with R = 0.12 + 0.05 cos 42 deg.
  // That triangle is acute, so the smallest enclosing circle is its circumcircle:
  // diameter = abc / (2 area).
  const double r = 0.12 + 0.05 * std::cos(42 * kDeg);
  const double a = 0.05, b = std::hypot(0.025, 2 * r);
  const double area = 0.5 * a * 2 * r;
  EXPECT_NEAR(g.max_opening_m, a * b * b / (2 * area), 1e-12);
  // At spread 90 deg F1 and F2 oppose along x: their tips are the diameter (the thumb is inside).
  EXPECT_NEAR(FingertipSpan(g, 0.0, M_PI / 2), 2 * (0.025 + r), 1e-12);
}

TEST(Gripper, AsiFingersAt120DegreesCloseOnTheAxis) {
  const Gripper g = LoadGripper("asi");
  ASSERT_EQ(g.fingers.size(), 3u);
  auto tips = FingerTips(g, 0.0, 0.0);
  for (int k = 0; k < 3; ++k) {
    const double h = 120 * kDeg * k;
    // Open: straight up from bases on a 0.05 m circle at z = 0.06, phalanxes 0.04 + 0.04 + 0.03.
    EXPECT_TRUE(tips[static_cast<size_t>(k)].isApprox(
        Eigen::Vector3d(0.05 * std::cos(h), 0.05 * std::sin(h), 0.17), 1e-9))
        << k << ": " << tips[static_cast<size_t>(k)].transpose();
  }
  // Equilateral tips: enclosing circle = their 0.05 m circle.
  EXPECT_NEAR(g.max_opening_m, 0.10, 1e-9);
  // Closed: each joint bent 15 deg towards the axis (cumulative 15, 30, 45 deg).
  tips = FingerTips(g, 1.0, 0.0);
  const double inward =
      0.04 * std::sin(15 * kDeg) + 0.04 * std::sin(30 * kDeg) + 0.03 * std::sin(45 * kDeg);
  const double up =
      0.04 * std::cos(15 * kDeg) + 0.04 * std::cos(30 * kDeg) + 0.03 * std::cos(45 * kDeg);
  EXPECT_TRUE(tips[1].isApprox(Eigen::Vector3d((0.05 - inward) * std::cos(120 * kDeg),
                                               (0.05 - inward) * std::sin(120 * kDeg), 0.06 + up),
                               1e-9));
  // Pairwise equal distances at any closure (three-fold symmetry).
  tips = FingerTips(g, 0.37, 0.0);
  EXPECT_NEAR((tips[0] - tips[1]).norm(), (tips[1] - tips[2]).norm(), 1e-12);
  EXPECT_NEAR((tips[0] - tips[1]).norm(), (tips[2] - tips[0]).norm(), 1e-12);
}

TEST(Gripper, SegmentsCoverPalmAndEveryFingerLink) {
  for (const char* name : {"parallel_jaw", "barrett", "asi"}) {
    const Gripper g = LoadGripper(name);
    const auto segments = GripperSegments(g, 0.3, g.default_spread_rad);
    ASSERT_FALSE(segments.empty());
    EXPECT_EQ(segments[0].part, "palm");
    const auto points = FingerPoints(g, 0.3, g.default_spread_rad);
    // Every segment's far end is a finger joint point or tip; each tip ends one segment.
    for (const auto& finger : points) {
      bool found = false;
      for (const auto& s : segments) found = found || s.b_m.isApprox(finger.back(), 1e-12);
      EXPECT_TRUE(found) << name;
    }
    for (const auto& s : segments) EXPECT_GT(s.radius_m, 0) << name << " " << s.part;
  }
}

TEST(Gripper, BadGripperFilesAreClearErrors) {
  // "puma560" is an arm, not a gripper. Unknown names are plain Errors (the CLI decides).
  for (const std::string name : {"no-such-gripper", "puma560"}) {
    const std::string why = CheckGripperName(name);
    EXPECT_NE(why.find("unknown gripper '" + name + "'"), std::string::npos) << why;
    try {
      LoadGripper(name);
      ADD_FAILURE() << name;
    } catch (const UsageError&) {
      ADD_FAILURE() << name << ": a library throws Error, not UsageError";
    } catch (const Error& e) {
      EXPECT_EQ(e.what(), why);
    }
  }
  EXPECT_EQ(CheckGripperName("barrett"), "");
  const pbdvr::testing::TempDir dir;
  const std::string path = dir.Path("g.json");
  const std::string ok_palm = R"("palm": {"a": [0,0,0], "b": [0,0,0.01], "radius": 0.02})";
  const std::string tcp = R"("flange_from_tcp": {"t": [0,0,0.1], "q": [1,0,0,0]})";
  for (
      const std::string& text :
      {std::string("{not json"), std::string(R"({"kind": "barrett", "fingers": []})"),
       R"({"kind": "claw", )" + tcp + ", " + ok_palm +
           R"(, "fingers": [{"base": {"t": [0,0,0], "q": [1,0,0,0]}, "joints": [{"type": "fixed"}]}]})",
       R"({"kind": "asi", )" + tcp + ", " + ok_palm +
           R"(, "fingers": [{"base": {"t": [0,0,0], "q": [1,0,0,0]}, "joints": [{"type": "revolute", "axis": [0,0,0], "open_deg": 0, "closed_deg": 1}]}]})",
       R"({"kind": "asi", )" + tcp + ", " + ok_palm +
           R"(, "fingers": [{"base": {"t": [0,0,0], "q": [1,0,0,0]}, "joints": [{"type": "hinge"}]}]})",
       R"({"kind": "asi", )" + tcp +
           R"(, "palm": {"a": [0,0,0], "b": [0,0,0], "radius": -1}, "fingers": [{"base": {"t": [0,0,0], "q": [1,0,0,0]}, "joints": [{"type": "fixed"}]}]})"}) {
    std::ofstream(path) << text;
    try {
      LoadGripper(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
}

}  // namespace
}  // namespace pbdvr::robot
