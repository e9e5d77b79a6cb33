#pragma once
// An MCAP writer after the public specification (mcap.dev/spec, major version 0): magic,
// Header, Schema and Channel records, Messages in compressed Chunks each followed by its
// Message Index records, Data End with the data-section CRC, a Summary section (Schemas,
// Channels, Chunk Indexes, Statistics, grouped by opcode) with its Summary Offset records, and
// the Footer with the summary CRC. Written for the ros2 profile (CDR messages, ros2msg schemas),
// but nothing here knows ROS.

#include <cstdint>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "pbdvr/core/enum_names.h"

namespace pbdvr::exporter {

enum class McapCompression { kNone, kZstd, kLz4 };
// In the order of --mcap.compression's choices.
inline constexpr EnumName<McapCompression> kMcapCompressionNames[] = {
    {McapCompression::kZstd, "zstd"},
    {McapCompression::kLz4, "lz4"},
    {McapCompression::kNone, "none"}};
McapCompression McapCompressionFromString(const std::string& name);  // "none", "zstd", "lz4"
// "zstd", "lz4", "none" (also the chunk records' compression field); empty for a value outside
// the enum.
std::string ToString(McapCompression c);

struct McapWriterOptions {
  McapCompression compression = McapCompression::kZstd;  // chunk compression
  uint64_t chunk_bytes = 1 << 20;  // a chunk is closed once its uncompressed records reach this
  std::string profile = "ros2";    // Header profile
  std::string library = "pbdvr";   // Header library (writer name and version)
};

class McapWriter {
 public:
  // Writes the magic and the Header to `out` at once; Finish() writes the rest.
  McapWriter(std::ostream& out, McapWriterOptions options);
  ~McapWriter();

  uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  uint16_t AddChannel(uint16_t schema_id, const std::string& topic,
                      const std::string& message_encoding,
                      const std::map<std::string, std::string>& metadata);
  // Messages may come in any time order; publish_time is the log time, sequence counts per
  // channel from 0.
  void AddMessage(uint16_t channel_id, uint64_t log_time_ns, const std::vector<uint8_t>& data);
  void Finish();

  uint64_t message_count() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pbdvr::exporter
