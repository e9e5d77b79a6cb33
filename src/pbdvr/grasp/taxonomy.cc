#include "pbdvr/grasp/taxonomy.h"

#include <charconv>

#include <fmt/format.h>

#include "pbdvr/core/error.h"

namespace pbdvr::grasp {

const GraspInfo* Taxonomy::Find(int label) const {
  for (const auto& c : classes) {
    if (c.label == label) return &c;
  }
  return nullptr;
}

const GraspInfo& Taxonomy::Get(int label) const {
  const GraspInfo* g = Find(label);
  if (!g) Fail("grasp label {} is not in taxonomy '{}' ({})", label, name, List());
  return *g;
}

int Taxonomy::Parse(std::string_view text) const {
  int value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (!text.empty() && ec == std::errc() && ptr == text.data() + text.size()) {
    return Find(value) ? value : 0;
  }
  for (const auto& g : classes) {
    if (g.name == text) return g.label;
  }
  return 0;
}

std::string Taxonomy::List(size_t max) const {
  std::string out;
  for (size_t i = 0; i < classes.size(); ++i) {
    if (i == max) return out + ", ...";
    out += fmt::format("{}{} {}", i ? ", " : "", classes[i].label, classes[i].name);
  }
  return out;
}

bool Taxonomy::SameClasses(const Taxonomy& other) const {
  if (classes.size() != other.classes.size()) return false;
  for (size_t i = 0; i < classes.size(); ++i) {
    const auto &a = classes[i], &b = other.classes[i];
    if (a.label != b.label || a.name != b.name || a.title != b.title || a.type != b.type) {
      return false;
    }
  }
  return true;
}

bool Taxonomy::IsThesis() const { return SameClasses(ThesisTaxonomy()); }

const Taxonomy& ThesisTaxonomy() {
  static const Taxonomy thesis = [] {
    Taxonomy t;
    t.name = "thesis";
    const auto add = [&](int label, const char* name, const char* title, bool power) {
      t.classes.push_back({label, name, title, power, power ? "power" : "precision"});
    };
    add(1, "hook", "Hook", true);
    add(2, "lateral_pinch", "Lateral Pinch", true);
    add(3, "power_sphere", "Circular Sphere", true);
    add(4, "large_diameter", "Large Diameter", true);
    add(5, "medium_wrap", "Medium Wrap", true);
    add(6, "precision_sphere", "Circular Sphere", false);
    add(7, "tripod", "Circular Tripod", false);
    add(8, "thumb_4_finger", "Thumb-4 Finger", false);
    add(9, "thumb_3_finger", "Thumb-3 Finger", false);
    add(10, "thumb_2_finger", "Thumb-2 Finger", false);
    add(11, "thumb_index_finger", "Thumb-Index Finger", false);
    return t;
  }();
  return thesis;
}

const GraspInfo& Grasp(int label) {
  if (label < 1 || label > kNumGrasps)
    Fail("grasp label {} is not one of 1..{}", label, kNumGrasps);
  return ThesisTaxonomy().classes[static_cast<size_t>(label - 1)];
}

int ParseGraspLabel(std::string_view text) { return ThesisTaxonomy().Parse(text); }

const std::array<std::string_view, kNumJointSlots>& JointNames() {
  static const std::array<std::string_view, kNumJointSlots> names = {"thumb_rotation",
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
                                                                     "wrist_yaw",
                                                                     "index_abduction"};
  return names;
}

int JointIndex(std::string_view name) {
  const auto& names = JointNames();
  for (int i = 0; i < kNumJointSlots; ++i) {
    if (names[static_cast<size_t>(i)] == name) return i;
  }
  return -1;
}

std::string JointList(JointMask m) {
  std::string out;
  for (int j = 0; j < kNumJointSlots; ++j) {
    if (HasJoint(m, j)) out += (out.empty() ? "" : ", ") + std::string(JointNames()[j]);
  }
  return out;
}

std::string LayoutName(JointMask m) {
  if (m == kJoints18) return "18-sensor";
  if (m == kJoints22) return "22-sensor";
  if (m == kJoints23) return "23-angle";
  if (m == (kJoints18 | kIndexAbduction)) return "18-sensor + index_abduction";
  return "custom";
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
