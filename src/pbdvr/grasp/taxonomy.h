#pragma once
// The grasp vocabulary: a taxonomy of grasp classes (by default the eleven grasps of the
// Cutkosky subset of thesis figure 5.2; any other from a JSON file, datasets/README.md,
// "Grasp taxonomy files"), the CyberGlove joints in the sensor order of devices/PROTOCOLS.md,
// and the hand elements (palm and phalanges) that can touch an object.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pbdvr::grasp {

inline constexpr int kNumGrasps = 11;  // classes of the thesis taxonomy
inline constexpr int kNumJoints = 22;  // the thesis's 22-sensor CyberGlove
// Joint slots of every supported glove layout: the 22 sensors, then index_abduction (the
// index finger's own abduction that CyberGlove III exports add: the 23-angle layout).
inline constexpr int kNumJointSlots = 23;
using JointAngles = std::array<double, kNumJointSlots>;

struct GraspInfo {
  int label = 0;       // 1..11 in the thesis; any positive id in a taxonomy file
  std::string name;    // snake_case, accepted in CSV files ("medium_wrap")
  std::string title;   // as printed in tables ("Medium Wrap")
  bool power = false;  // type == "power"
  std::string type;    // "power", "precision" or "intermediate"
};

class Taxonomy {
 public:
  std::string name;                // "thesis" for the built-in one
  std::string source;              // file it was read from ("" for the built-in one)
  std::vector<GraspInfo> classes;  // ascending label, unique labels and names

  const GraspInfo* Find(int label) const;  // nullptr when unknown
  const GraspInfo& Get(int label) const;   // throws pbdvr::Error when unknown
  // A label from text: the number ("5") or the name ("medium_wrap"). 0 when unknown.
  int Parse(std::string_view text) const;
  // "1 hook, 2 lateral_pinch, ..." (at most `max` entries, then "...").
  std::string List(size_t max = 12) const;
  bool SameClasses(const Taxonomy& other) const;
  bool IsThesis() const;
};

// The eleven grasps of thesis figure 5.2.
const Taxonomy& ThesisTaxonomy();

// Thesis grasp `label` (1..11); throws pbdvr::Error otherwise.
const GraspInfo& Grasp(int label);
// A thesis label from text: the number ("5") or the name ("medium_wrap"). 0 when unknown.
int ParseGraspLabel(std::string_view text);

// Joint column names, index = slot (thumb_rotation ... wrist_yaw, index_abduction).
const std::array<std::string_view, kNumJointSlots>& JointNames();
// Index of a joint name, -1 when unknown.
int JointIndex(std::string_view name);

// Sets of joint slots (bit j = slot j). Glove layouts recognised by column names:
using JointMask = uint32_t;
inline constexpr JointMask kJoints22 = (JointMask{1} << kNumJoints) - 1;  // 22-sensor glove
inline constexpr JointMask kDipJoints = (1u << 6) | (1u << 9) | (1u << 13) | (1u << 17);
inline constexpr JointMask kJoints18 = kJoints22 & ~kDipJoints;  // 18 sensors: no DIP
inline constexpr JointMask kIndexAbduction = 1u << 22;
inline constexpr JointMask kJoints23 = kJoints22 | kIndexAbduction;  // CyberGlove III export
inline bool HasJoint(JointMask m, int j) { return (m >> j) & 1u; }
// "index_dip, middle_dip" for the joints in `m`.
std::string JointList(JointMask m);
// "18-sensor", "22-sensor", "23-angle" or "custom".
std::string LayoutName(JointMask m);

// Hand elements for contacts, named as the hand model names its segments (hand/hand_model.h):
// palm and {thumb,index,middle,ring,pinky}_{proximal,middle,distal} (for the thumb: metacarpal,
// proximal and distal phalanx): 16 in all.
inline constexpr int kNumHandParts = 16;
const std::array<std::string_view, kNumHandParts>& HandParts();
int HandPartIndex(std::string_view name);  // -1 when unknown

}  // namespace pbdvr::grasp
