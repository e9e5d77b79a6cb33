#include "pbdvr/export/mcap_writer.h"

#include <sstream>

#include <gtest/gtest.h>
#include <zlib.h>

#include "pbdvr/core/error.h"

namespace pbdvr::exporter {
namespace {

uint64_t U64(const std::string& b, std::size_t at) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(b[at + i]);
  return v;
}
uint32_t U32(const std::string& b, std::size_t at) {
  return static_cast<uint32_t>(U64(b + std::string(8, '\0'), at) & 0xFFFFFFFFu);
}
uint32_t Crc(const std::string& b, std::size_t from, std::size_t to) {
  return static_cast<uint32_t>(
      crc32(0, reinterpret_cast<const Bytef*>(b.data() + from), static_cast<uInt>(to - from)));
}

std::string Write(McapCompression c, int messages) {
  std::ostringstream out;
  McapWriterOptions o;
  o.compression = c;
  o.chunk_bytes = 100;  // several chunks
  McapWriter w(out, o);
  const uint16_t s = w.AddSchema("std_msgs/msg/String", "ros2msg", "string data\n");
  const uint16_t ch = w.AddChannel(s, "/a", "cdr", {{"k", "v"}});
  for (int i = 0; i < messages; ++i) {
    w.AddMessage(ch, 1000 + i, {0, 1, 0, 0, 1, 0, 0, 0, 0});
  }
  w.Finish();
  return out.str();
}

// The layout the specification requires, walked record by record from the footer back.
void CheckLayout(const std::string& b) {
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(b.size(), 16u + 29u);
  EXPECT_EQ(b.substr(0, 8), magic);
  EXPECT_EQ(b.substr(b.size() - 8), magic);
  const std::size_t footer = b.size() - 8 - 29;  // opcode, length, 8 + 8 + 4
  ASSERT_EQ(static_cast<uint8_t>(b[footer]), 0x02);
  EXPECT_EQ(U64(b, footer + 1), 20u);
  const uint64_t summary_start = U64(b, footer + 9);
  const uint64_t offsets_start = U64(b, footer + 17);
  ASSERT_GT(summary_start, 0u);
  ASSERT_GT(offsets_start, summary_start);
  // Data End right before the summary, with the CRC of every byte before it.
  const std::size_t data_end = summary_start - 13;
  ASSERT_EQ(static_cast<uint8_t>(b[data_end]), 0x0F);
  EXPECT_EQ(U32(b, data_end + 9), Crc(b, 0, data_end));
  // The footer's CRC: from the summary start through summary_offset_start.
  EXPECT_EQ(U32(b, footer + 25), Crc(b, summary_start, footer + 25));
  // Summary offsets each name a group that starts with a record of their opcode.
  for (std::size_t at = offsets_start; at < footer;) {
    ASSERT_EQ(static_cast<uint8_t>(b[at]), 0x0E);
    const uint8_t op = static_cast<uint8_t>(b[at + 9]);
    EXPECT_EQ(static_cast<uint8_t>(b[U64(b, at + 10)]), op);
    at += 9 + U64(b, at + 1);
  }
}

TEST(McapWriter, LayoutAndCrcsForEveryCompression) {
  for (auto c : {McapCompression::kNone, McapCompression::kZstd, McapCompression::kLz4}) {
    SCOPED_TRACE(ToString(c));
    CheckLayout(Write(c, 40));
  }
}

TEST(McapWriter, EmptyFileIsStillValid) { CheckLayout(Write(McapCompression::kZstd, 0)); }

TEST(McapWriter, SameInputSameBytes) {
  EXPECT_EQ(Write(McapCompression::kZstd, 25), Write(McapCompression::kZstd, 25));
}

TEST(McapWriter, UnknownChannelIsRefused) {
  std::ostringstream out;
  McapWriter w(out, {});
  EXPECT_THROW(w.AddMessage(3, 0, {}), Error);
}

TEST(McapWriter, CompressionNames) {
  EXPECT_EQ(McapCompressionFromString("lz4"), McapCompression::kLz4);
  EXPECT_THROW(McapCompressionFromString("gzip"), Error);
}

}  // namespace
}  // namespace pbdvr::exporter
