// Arm + gripper compositions: the tool frame is the gripper's TCP, the gripper's capsules ride
// on the flange.
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "pbdvr/robot/arm/capsules.h"
#include "pbdvr/robot/arm/kinematics.h"
#include "pbdvr/robot/arm/model_info.h"
#include "pbdvr/robot/gripper/gripper.h"
#include "testing/temp_dir.h"

namespace pbdvr::robot {
namespace {

Eigen::VectorXd RandomConfiguration(const RobotModel& m, Rng& rng) {
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i) q[i] = rng.Uniform(m.Lower()[i], m.Upper()[i]);
  return q;
}

std::string ScratchFile(const std::string& name, const std::string& text) {
  const std::string path = pbdvr::testing::SuiteTempPath("model", name);
  std::ofstream(path) << text;
  return path;
}

TEST(Composition, ToolIsTheGripperTcpOnTheArmFlange) {
  const RobotModel arm = LoadRobotModel("puma560");
  for (const char* gripper : {"barrett", "parallel_jaw", "asi"}) {
    const RobotModel m = LoadRobotModel(std::string("puma560+") + gripper);
    const Gripper g = LoadGripper(gripper);
    ASSERT_TRUE(m.gripper.has_value());
    EXPECT_EQ(m.name, std::string("puma560+") + gripper);
    EXPECT_EQ(m.dof(), arm.dof());
    EXPECT_TRUE(m.flange_from_tool.isApprox(g.flange_from_tcp));
    Rng rng(7);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = RandomConfiguration(arm, rng);
      const Eigen::Isometry3d base_from_flange = LinkFrames(arm, q)[static_cast<size_t>(arm.dof())];
      const Eigen::Isometry3d expected = base_from_flange * g.flange_from_tcp;
      EXPECT_TRUE(ForwardKinematics(m, q).matrix().isApprox(expected.matrix(), 1e-12)) << gripper;
      // Puma's flange_from_tool is the identity, so the arm's FK is its flange.
      EXPECT_TRUE((ForwardKinematics(arm, q) * g.flange_from_tcp).isApprox(expected, 1e-12));
    }
  }
}

TEST(Composition, FileAndNameGiveTheSameModel) {
  const RobotModel by_name = LoadRobotModel("puma560+barrett");
  const RobotModel by_file = LoadRobotModel("puma560_barrett");
  EXPECT_EQ(by_file.name, "puma560_barrett");
  ASSERT_TRUE(by_file.gripper.has_value());
  const Eigen::VectorXd q = by_name.Home();
  EXPECT_TRUE(ForwardKinematics(by_name, q).isApprox(ForwardKinematics(by_file, q), 1e-12));
  EXPECT_EQ(RobotCapsules(by_name, q).size(), RobotCapsules(by_file, q).size());
}

TEST(Composition, MountOffsetIsCarriedToTheTcpAndTheFingers) {
  Eigen::Isometry3d flange_from_gripper = Eigen::Isometry3d::Identity();
  flange_from_gripper.translation() = Eigen::Vector3d(0, 0, 0.05);
  flange_from_gripper.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
  const Gripper g = LoadGripper("parallel_jaw");
  const RobotModel m = MountGripper(LoadRobotModel("puma560"), g, flange_from_gripper);
  EXPECT_TRUE(m.flange_from_tool.isApprox(flange_from_gripper * g.flange_from_tcp, 1e-12));
  const auto tips = FingerTips(*m.gripper, 0, 0);
  const auto tips0 = FingerTips(g, 0, 0);
  for (size_t i = 0; i < tips.size(); ++i) {
    EXPECT_TRUE(tips[i].isApprox(flange_from_gripper * tips0[i], 1e-12));
  }
  // A composition file with the same mount.
  const std::string path = ScratchFile("mounted.json",
                                       R"({"arm": "puma560", "gripper": "parallel_jaw",
          "flange_from_gripper": {"t": [0, 0, 0.05], "q": [0.7071067811865476, 0, 0, 0.7071067811865476]}})");
  const RobotModel f = LoadRobotModel(path);
  EXPECT_TRUE(f.flange_from_tool.isApprox(m.flange_from_tool, 1e-9));
}

TEST(Composition, GripperCapsulesMoveWithTheFlange) {
  const RobotModel m = LoadRobotModel("puma560+barrett");
  const RobotModel arm = LoadRobotModel("puma560");
  Rng rng(9);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(m, rng);
    const Eigen::Isometry3d base_from_flange = LinkFrames(m, q)[6];
    const auto capsules = RobotCapsules(m, q, 0.5, 0.3);
    const auto segments = GripperSegments(*m.gripper, 0.5, 0.3);
    const auto arm_capsules = RobotCapsules(arm, q);
    // The arm's links, then palm and finger links; the bare arm's tool stub is gone (the Puma's
    // tool is on its flange: zero length, so none there either).
    ASSERT_EQ(capsules.size(), arm_capsules.size() + segments.size());
    for (size_t i = 0; i < segments.size(); ++i) {
      const Capsule& c = capsules[arm_capsules.size() + i];
      EXPECT_EQ(c.part, segments[i].part);
      EXPECT_TRUE(c.a_m.isApprox(base_from_flange * segments[i].a_m, 1e-12));
      EXPECT_TRUE(c.b_m.isApprox(base_from_flange * segments[i].b_m, 1e-12));
      EXPECT_EQ(c.radius_m, segments[i].radius_m);
      EXPECT_FALSE(c.may_touch_support);
    }
    // The default overload is the open hand at its default spread.
    const auto open = RobotCapsules(m, q);
    const auto open_explicit = RobotCapsules(m, q, 0.0, m.gripper->default_spread_rad);
    ASSERT_EQ(open.size(), open_explicit.size());
    for (size_t i = 0; i < open.size(); ++i)
      EXPECT_TRUE(open[i].b_m.isApprox(open_explicit[i].b_m));
  }
}

TEST(Composition, ParallelJawTipsOnTheArmAreMaxOpeningApart) {
  const RobotModel m = LoadRobotModel("manus+parallel_jaw");
  const Eigen::VectorXd q = m.Home();
  const Eigen::Isometry3d base_from_flange = LinkFrames(m, q)[6];
  const auto tips = FingerTips(*m.gripper, 0.0, 0.0);
  ASSERT_EQ(tips.size(), 2u);
  // Analytic: jaw centre lines 2 x 0.04 m apart when open.
  EXPECT_NEAR(m.gripper->max_opening_m, 0.08, 1e-12);
  EXPECT_NEAR(((base_from_flange * tips[0]) - (base_from_flange * tips[1])).norm(), 0.08, 1e-12);
  // And the jaws' capsules end at those tips.
  const auto capsules = RobotCapsules(m, q, 0.0, 0.0);
  int jaws = 0;
  for (const Capsule& c : capsules) {
    if (c.part.rfind("jaw", 0) == 0) {
      ++jaws;
      EXPECT_TRUE(c.b_m.isApprox(base_from_flange * tips[static_cast<size_t>(jaws - 1)], 1e-12));
    }
  }
  EXPECT_EQ(jaws, 2);
}

TEST(Composition, DescribedFingertipsAreTheFlangeTimesTheGripperTips) {
  // robot-model's JSON: the fingertips in the base frame, against forward kinematics here.
  const RobotModel m = LoadRobotModel("puma560+parallel_jaw");
  Eigen::VectorXd q = m.Home();
  q[1] += 0.3;
  q[4] -= 0.2;
  const ModelInfo info = DescribeModel(m, q, 0.5, 0.0);
  const Eigen::Isometry3d base_from_flange = LinkFrames(m, q)[6];
  const auto tips = FingerTips(*m.gripper, 0.5, 0.0);
  const Json& shown = info.json.at("gripper").at("fingertips");
  ASSERT_EQ(shown.size(), tips.size());
  for (size_t i = 0; i < tips.size(); ++i) {
    const Eigen::Vector3d expected = base_from_flange * tips[i];
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(shown[i][k].get<double>(), expected[k], 1e-12);
  }
}

TEST(Composition, BadCompositionsAreClearErrors) {
  // Unknown names are plain Errors with CheckRobotName's text: only the CLI knows whether the
  // name was typed by the user (a usage error there).
  for (const std::string name : {"puma560+no-such-gripper", "no-such-arm+barrett", ""}) {
    const std::string why = CheckRobotName(name);
    EXPECT_FALSE(why.empty()) << name;
    try {
      LoadRobotModel(name);
      ADD_FAILURE() << name;
    } catch (const UsageError& e) {
      ADD_FAILURE() << name << ": a library throws Error, not UsageError: " << e.what();
    } catch (const Error& e) {
      EXPECT_EQ(e.what(), why);
    }
  }
  EXPECT_NE(CheckRobotName("no-such-arm+barrett").find("unknown robot 'no-such-arm'"),
            std::string::npos);
  EXPECT_NE(CheckRobotName("puma560+no-such-gripper").find("unknown gripper 'no-such-gripper'"),
            std::string::npos);
  EXPECT_EQ(CheckRobotName("puma560"), "");
  EXPECT_EQ(CheckRobotName("puma560+barrett"), "");
  try {
    LoadRobotModel("barrett");
    FAIL() << "a gripper alone is not an arm";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gripper"), std::string::npos) << e.what();
  }
  std::string path = ScratchFile("bad1.json", R"({"arm": "puma560", "gripper": "nope"})");
  try {
    LoadRobotModel(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  path = ScratchFile("bad2.json", R"({"arm": "nope", "gripper": "barrett"})");
  EXPECT_THROW(LoadRobotModel(path), Error);
  path = ScratchFile("bad3.json", R"({"arm": "puma560"})");
  EXPECT_THROW(LoadRobotModel(path), Error);
  path = ScratchFile("bad4.json", R"({"arm": 3, "gripper": "barrett"})");
  EXPECT_THROW(LoadRobotModel(path), Error);
  EXPECT_EQ(CheckRobotName(""), "empty robot name");
}

TEST(Composition, KnownNamesListArmsAndCompositionsNotGrippers) {
  const auto robots = KnownRobots();
  const auto grippers = KnownGrippers();
  for (const char* arm : {"puma560", "manus", "spider", "puma560_barrett"}) {
    EXPECT_NE(std::find(robots.begin(), robots.end(), arm), robots.end()) << arm;
  }
  for (const char* g : {"barrett", "parallel_jaw", "asi"}) {
    EXPECT_EQ(std::find(robots.begin(), robots.end(), g), robots.end()) << g;
    EXPECT_NE(std::find(grippers.begin(), grippers.end(), g), grippers.end()) << g;
  }
}

}  // namespace
}  // namespace pbdvr::robot
