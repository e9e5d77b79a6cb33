#include "pbdvr/export/cdr.h"

#include <bit>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"

#include "pbdvr/export/ros2_messages.h"

namespace pbdvr::exporter {
namespace {

static_assert(std::endian::native == std::endian::little, "CdrWriter copies little-endian values");

using Bytes = std::vector<uint8_t>;

TEST(Cdr, StringIsLengthWithNulThenBytes) {
  // std_msgs/String "hi": header, length 3 (with NUL), 'h' 'i' NUL.
  EXPECT_EQ(SerializeString("hi"), (Bytes{0, 1, 0, 0, 3, 0, 0, 0, 'h', 'i', 0}));
}

TEST(Cdr, DoublesAlignToEightFromTheEndOfTheHeader) {
  CdrWriter w;
  w.Uint8(7);
  w.Float64(1.0);  // 1.0 = 0x3FF0000000000000
  EXPECT_EQ(w.bytes(), (Bytes{0, 1, 0, 0, 7, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xF0, 0x3F}));
}

TEST(Cdr, JointStateLayout) {
  JointState js;
  js.header = {1'500'000'000, "g"};  // 1 s + 500,000,000 ns
  js.names = {"a"};
  js.positions = {2.0};
  const Bytes b = SerializeJointState(js);
  const Bytes want = {0, 1, 0, 0,                                 // encapsulation
                      1, 0, 0, 0, 0,   0x65, 0xCD, 0x1D,          // sec 1, nanosec 500000000
                      2, 0, 0, 0, 'g', 0,                         // frame_id
                      0, 0,                                       // align to 4
                      1, 0, 0, 0, 2,   0,    0,    0,    'a', 0,  // name[1]
                      0, 0,                                       // align to 4
                      1, 0, 0, 0,                                 // position[1], at 28: 2.0 at 32
                      0, 0, 0, 0, 0,   0,    0,    0x40, 0,   0,
                      0, 0, 0, 0, 0,   0};  // velocity[0], effort[0]
  EXPECT_EQ(b, want);
}

TEST(Cdr, NegativeTimesFloorToSecondsAndPositiveNanoseconds) {
  const Bytes b = SerializePoseStamped({{-1, "w"}, {}});
  // sec -1, nanosec 999999999
  EXPECT_EQ(Bytes(b.begin() + 4, b.begin() + 12),
            (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xC9, 0x9A, 0x3B}));
}

TEST(Ros2Schema, TopLevelFirstThenEveryDependencyOnce) {
  const std::string s = Ros2MsgSchema(kTfMessageType);
  EXPECT_EQ(s.rfind("geometry_msgs/TransformStamped[] transforms\n", 0), 0u);
  const std::string sep = std::string(80, '=') + "\n";
  for (const char* dep : {"MSG: geometry_msgs/TransformStamped\n", "MSG: std_msgs/Header\n",
                          "MSG: builtin_interfaces/Time\n", "MSG: geometry_msgs/Transform\n",
                          "MSG: geometry_msgs/Vector3\n", "MSG: geometry_msgs/Quaternion\n"}) {
    const auto at = s.find(sep + dep);
    ASSERT_NE(at, std::string::npos) << dep;
    EXPECT_EQ(s.find(sep + dep, at + 1), std::string::npos) << dep;
  }
  EXPECT_THROW(Ros2MsgSchema("foo_msgs/msg/Bar"), Error);
}

}  // namespace
}  // namespace pbdvr::exporter
