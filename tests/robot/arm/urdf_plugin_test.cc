// libpbdvr_urdf.so (pbdvr/robot/arm/urdf_plugin_api.h) called directly: the plain tree of a
// small URDF (links by name, collision geometries, joints with their origin, axis and limits,
// the root) and a parse error as urdfdom's message, nothing printed.
#include "pbdvr/robot/arm/urdf_plugin_api.h"

#include <string>

#include <gtest/gtest.h>

#include "pbdvr/core/plugin.h"

namespace pbdvr::robot {
namespace {

constexpr const char* kPluginArm = R"(<robot name="plugged">
  <link name="root"/>
  <link name="b"><collision><geometry><cylinder radius="0.03" length="1"/></geometry></collision>
    <collision><geometry><mesh filename="b.stl"/></geometry></collision></link>
  <link name="a"><collision><geometry><box size="0.3 0.1 0.06"/></geometry></collision></link>
  <joint name="j1" type="revolute">
    <parent link="root"/><child link="a"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="2" effort="1"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="a"/><child link="b"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
</robot>
)";

TEST(UrdfPlugin, ParsesIntoAPlainTree) {
  const UrdfTree t = Plugin<UrdfApi>().parse(kPluginArm);
  ASSERT_TRUE(t.ok) << t.error;
  EXPECT_EQ(t.name, "plugged");
  ASSERT_EQ(t.links.size(), 3u);  // by name, as urdfdom keeps them
  EXPECT_EQ(t.links[0].name, "a");
  EXPECT_EQ(t.links[1].name, "b");
  EXPECT_EQ(t.links[2].name, "root");
  EXPECT_EQ(t.root_link, 2);
  EXPECT_EQ(t.links[2].parent_link, -1);
  EXPECT_EQ(t.links[2].child_links, 1);
  EXPECT_EQ(t.links[1].parent_link, 0);
  EXPECT_EQ(t.links[1].child_links, 0);
  ASSERT_EQ(t.links[0].collisions.size(), 1u);
  EXPECT_EQ(t.links[0].collisions[0].kind, UrdfGeometry::kBox);
  EXPECT_DOUBLE_EQ(t.links[0].collisions[0].box_size_m[1], 0.1);
  ASSERT_EQ(t.links[1].collisions.size(), 2u);
  EXPECT_EQ(t.links[1].collisions[0].kind, UrdfGeometry::kCylinder);
  EXPECT_DOUBLE_EQ(t.links[1].collisions[0].radius_m, 0.03);
  EXPECT_EQ(t.links[1].collisions[1].kind, UrdfGeometry::kOther);
  ASSERT_EQ(t.joints.size(), 2u);
  const UrdfJointNode& j2 = t.joints[static_cast<size_t>(t.links[1].parent_joint)];
  EXPECT_EQ(j2.name, "j2");
  EXPECT_EQ(j2.type, UrdfJointNode::kContinuous);
  EXPECT_EQ(j2.parent_link, "a");
  EXPECT_EQ(j2.child_link, "b");
  EXPECT_DOUBLE_EQ(j2.parent_from_joint.xyz[0], 0.3);
  EXPECT_DOUBLE_EQ(j2.axis[0], 1.0);
  const UrdfJointNode& j1 = t.joints[static_cast<size_t>(t.links[0].parent_joint)];
  EXPECT_EQ(j1.type, UrdfJointNode::kRevolute);
  ASSERT_TRUE(j1.has_limits);
  EXPECT_DOUBLE_EQ(j1.lower, -1.0);
  EXPECT_DOUBLE_EQ(j1.upper, 1.0);
  EXPECT_DOUBLE_EQ(j1.velocity, 2.0);
  EXPECT_DOUBLE_EQ(j1.parent_from_joint.wxyz[0], 1.0);
}

TEST(UrdfPlugin, ParseErrorIsUrdfdomsMessageAndNothingIsPrinted) {
  ::testing::internal::CaptureStderr();
  const UrdfTree t = Plugin<UrdfApi>().parse(
      "<robot name='x'><link name='a'/><link name='b'/>"
      "</robot>");
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_FALSE(t.ok);
  EXPECT_NE(t.error.find("Two root links"), std::string::npos) << t.error;
  EXPECT_TRUE(printed.empty()) << printed;
}

}  // namespace
}  // namespace pbdvr::robot
