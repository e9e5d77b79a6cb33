#include "pbdvr/grasp/taxonomy.h"

#include <charconv>

#include "pbdvr/core/error.h"

namespace pbdvr::grasp {
namespace {

const std::array<GraspInfo, kNumGrasps>& Grasps() {
  static const std::array<GraspInfo, kNumGrasps> grasps = {{
      {1, "hook", "Hook", true},
      {2, "lateral_pinch", "Lateral Pinch", true},
      {3, "power_sphere", "Circular Sphere", true},
      {4, "large_diameter", "Large Diameter", true},
      {5, "medium_wrap", "Medium Wrap", true},
      {6, "precision_sphere", "Circular Sphere", false},
      {7, "tripod", "Circular Tripod", false},
      {8, "thumb_4_finger", "Thumb-4 Finger", false},
      {9, "thumb_3_finger", "Thumb-3 Finger", false},
      {10, "thumb_2_finger", "Thumb-2 Finger", false},
      {11, "thumb_index_finger", "Thumb-Index Finger", false},
  }};
  return grasps;
}

}  // namespace

const GraspInfo& Grasp(int label) {
  if (label < 1 || label > kNumGrasps)
    Fail("grasp label {} is not one of 1..{}", label, kNumGrasps);
  return Grasps()[static_cast<size_t>(label - 1)];
}

int ParseGraspLabel(std::string_view text) {
  int value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (!text.empty() && ec == std::errc() && ptr == text.data() + text.size()) {
    return value >= 1 && value <= kNumGrasps ? value : 0;
  }
  for (const auto& g : Grasps()) {
    if (g.name == text) return g.label;
  }
  return 0;
}

const std::array<std::string_view, kNumJoints>& JointNames() {
  static const std::array<std::string_view, kNumJoints> names = {"thumb_rotation",
                                                                 "thumb_mcp",
                                                                 "thumb_ip",
                                                                 "thumb_abduction",
                                                                 "index_mcp",
                                                                 "index_pip",
                                                                 "index_dip",
                                                                 "middle_mcp",
                                                                 "middle_pip",
                                                                 "middle_dip",
                                                                 "middle_index_abduction",
                                                                 "ring_mcp",
                                                                 "ring_pip",
                                                                 "ring_dip",
                                                                 "ring_middle_abduction",
                                                                 "pinky_mcp",
                                                                 "pinky_pip",
                                                                 "pinky_dip",
                                                                 "pinky_ring_abduction",
                                                                 "palm_arch",
                                                                 "wrist_pitch",
                                                                 "wrist_yaw"};
  return names;
}

int JointIndex(std::string_view name) {
  const auto& names = JointNames();
  for (int i = 0; i < kNumJoints; ++i) {
    if (names[static_cast<size_t>(i)] == name) return i;
  }
  return -1;
}

const std::array<std::string_view, kNumHandParts>& HandParts() {
  static const std::array<std::string_view, kNumHandParts> parts = {
      "palm",           "thumb_proximal", "thumb_middle",  "thumb_distal",
      "index_proximal", "index_middle",   "index_distal",  "middle_proximal",
      "middle_middle",  "middle_distal",  "ring_proximal", "ring_middle",
      "ring_distal",    "pinky_proximal", "pinky_middle",  "pinky_distal"};
  return parts;
}

int HandPartIndex(std::string_view name) {
  const auto& parts = HandParts();
  for (int i = 0; i < kNumHandParts; ++i) {
    if (parts[static_cast<size_t>(i)] == name) return i;
  }
  return -1;
}

}  // namespace pbdvr::grasp
