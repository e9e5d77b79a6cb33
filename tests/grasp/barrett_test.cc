#include "pbdvr/grasp/barrett.h"

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "test_util.h"

namespace pbdvr::grasp {
namespace {

TEST(GraspBarrett, DefaultsEqualTheConfigFile) {
  const BarrettConfig d = DefaultBarrettConfig();
  EXPECT_EQ(d.Check(), "");
  const BarrettConfig f =
      ReadBarrettConfig(std::string(PBDVR_SOURCE_DIR) + "/datasets/grasp/barrett.json");
  EXPECT_EQ(f.source_joints, d.source_joints);
  for (int k = 0; k < kBarrettDofs; ++k) {
    EXPECT_NEAR(f.gains[k], d.gains[k], 1e-12);
    EXPECT_NEAR(f.lower_rad[k], d.lower_rad[k], 1e-12);
    EXPECT_NEAR(f.upper_rad[k], d.upper_rad[k], 1e-12);
  }
  EXPECT_NEAR(f.distal_ratio, d.distal_ratio, 1e-12);
  EXPECT_NEAR(f.distal_max_rad, d.distal_max_rad, 1e-12);
  EXPECT_EQ(f.groups, d.groups);
}

TEST(GraspBarrett, ProportionalMapInsideTheLimits) {
  const BarrettConfig c = DefaultBarrettConfig();
  JointAngles a{};
  a[2] = 0.6;  // thumb_ip
  a[5] = 0.9;  // index_pip
  a[8] = 1.0;  // middle_pip
  a[3] = 0.5;  // thumb_abduction
  const auto b = MapToBarrett(c, a);
  EXPECT_DOUBLE_EQ(b.joints_rad[0], c.gains[0] * 0.6);
  EXPECT_DOUBLE_EQ(b.joints_rad[1], 1.4 * 0.9);
  EXPECT_DOUBLE_EQ(b.joints_rad[2], 1.4 * 1.0);
  EXPECT_DOUBLE_EQ(b.joints_rad[3], 1.2 * 0.5);
  EXPECT_DOUBLE_EQ(b.distal_rad[1], 1.4 * 0.9 / 3.0);
  for (bool k : b.clamped) EXPECT_FALSE(k);
}

TEST(GraspBarrett, MappingRespectsJointLimits) {
  const BarrettConfig c = DefaultBarrettConfig();
  Rng rng(4);
  for (int i = 0; i < 2000; ++i) {
    JointAngles a{};
    for (auto& v : a) v = rng.Uniform(-3.0, 3.0);
    const auto b = MapToBarrett(c, a);
    for (int k = 0; k < kBarrettDofs; ++k) {
      EXPECT_GE(b.joints_rad[k], c.lower_rad[k]);
      EXPECT_LE(b.joints_rad[k], c.upper_rad[k]);
      const double raw = c.gains[k] * a[c.source_joints[k]];
      EXPECT_EQ(b.clamped[k], raw < c.lower_rad[k] || raw > c.upper_rad[k]);
    }
    for (double d : b.distal_rad) {
      EXPECT_GE(d, 0.0);
      EXPECT_LE(d, c.distal_max_rad);
    }
  }
  JointAngles bad{};
  bad[5] = std::nan("");
  EXPECT_THROW(MapToBarrett(c, bad), Error);
}

TEST(GraspBarrett, DatabaseGroupsPrismaticPrecisionGrasps) {
  const BarrettConfig c = DefaultBarrettConfig();
  std::vector<Posture> p = {
      testing::MakePosture("u", 1, 8, 0.5), testing::MakePosture("u", 2, 10, 0.7),
      testing::MakePosture("u", 3, 11, 0.9), testing::MakePosture("u", 4, 4, 0.3),
      testing::MakePosture("v", 1, 9, 0.2)};
  const GraspDatabase db = BuildGraspDatabase(c, p);
  ASSERT_EQ(db.users.size(), 2u);
  ASSERT_EQ(db.users.at("u").size(), 2u);  // 10 (from 8, 10, 11) and 4
  const auto& e = db.Query("u", 10);
  EXPECT_EQ(e.samples, 3);
  EXPECT_NEAR(e.joints_rad[1], 1.4 * 0.7, 1e-12);  // mean of 0.5, 0.7, 0.9
  EXPECT_EQ(db.Query("v", 10).samples, 1);
  EXPECT_THROW(db.Query("u", 3), Error);
  EXPECT_THROW(db.Query("w", 10), Error);
  const GraspDatabase back = GraspDatabaseFromJson(GraspDatabaseToJson(db), "db.json");
  EXPECT_EQ(back.Query("u", 4).joints_rad, db.Query("u", 4).joints_rad);
}

TEST(GraspBarrett, BadConfigIsAnError) {
  Json j = BarrettConfigToJson(DefaultBarrettConfig());
  j["dofs"]["f1"]["source_joint"] = "elbow";
  EXPECT_THROW(BarrettConfigFromJson(j, "b.json"), Error);
  j = BarrettConfigToJson(DefaultBarrettConfig());
  j["dofs"]["spread"]["upper_deg"] = -5;
  EXPECT_THROW(BarrettConfigFromJson(j, "b.json"), Error);
  j = BarrettConfigToJson(DefaultBarrettConfig());
  j["dofs"].erase("f2");
  EXPECT_THROW(BarrettConfigFromJson(j, "b.json"), Error);
}

}  // namespace
}  // namespace pbdvr::grasp
