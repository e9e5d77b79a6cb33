#pragma once
// pbdvr data as MCAP files for Foxglove and ROS 2 (rosbag2's MCAP storage): a session (glove
// angles, tracker stations, objects, events, the scene), a `learn` output folder (one path per
// cluster, joint trajectories where the robot was solved), a `simulate` output folder (the
// joint trajectory, joint states over time, the verdict), or one trajectory JSON. Topics and
// types are listed in datasets/README.md ("MCAP export").

#include <cstdint>
#include <map>
#include <string>

#include "pbdvr/export/mcap_writer.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::exporter {

struct McapExportOptions {
  McapCompression compression = McapCompression::kZstd;  // chunk compression
  int64_t chunk_kib = 1024;  // uncompressed size at which a chunk is closed (KiB)

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section = "mcap");
};

enum class McapSource { kSession, kLearn, kSimulate, kTrajectory };
std::string ToString(McapSource s);
// What `path` holds: a .db session, a learn or simulate output folder, or a trajectory JSON.
// Throws a pbdvr::Error saying what was expected otherwise.
McapSource DetectMcapSource(const std::string& path);

struct McapExportResult {
  McapSource source = McapSource::kSession;
  std::map<std::string, uint64_t> messages_per_topic;
  uint64_t messages = 0;
  std::string summary;  // one line
};

// Writes `output` atomically (nothing is left behind on failure).
McapExportResult ExportMcap(const McapExportOptions& options, const std::string& input,
                            const std::string& output);

}  // namespace pbdvr::exporter
