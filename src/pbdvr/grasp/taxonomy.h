#pragma once
// The grasp vocabulary of thesis chapter 5: the eleven grasps of the Cutkosky subset (figure
// 5.2), the 22 CyberGlove joints in the sensor order of devices/PROTOCOLS.md, and the hand
// elements (palm and phalanges) that can touch an object.

#include <array>
#include <string>
#include <string_view>

namespace pbdvr::grasp {

inline constexpr int kNumGrasps = 11;
inline constexpr int kNumJoints = 22;

struct GraspInfo {
  int label = 0;           // 1..11 as in figure 5.2
  std::string_view name;   // snake_case, accepted in CSV files ("medium_wrap")
  std::string_view title;  // as printed in table 5.2 ("Medium Wrap")
  bool power = false;      // power (1-5) or precision (6-11) side of the grasp tree
};

// Grasp `label` (1..11); throws pbdvr::Error otherwise.
const GraspInfo& Grasp(int label);
// A label from text: the number ("5") or the name ("medium_wrap"). Returns 0 when unknown.
int ParseGraspLabel(std::string_view text);

// Joint column names of the postures CSV, index = sensor number (thumb_rotation ... wrist_yaw).
const std::array<std::string_view, kNumJoints>& JointNames();
// Index of a joint name, -1 when unknown.
int JointIndex(std::string_view name);

// Hand elements for contacts, named as the hand model names its segments (hand/hand_model.h):
// palm and {thumb,index,middle,ring,pinky}_{proximal,middle,distal} (for the thumb: metacarpal,
// proximal and distal phalanx): 16 in all.
inline constexpr int kNumHandParts = 16;
const std::array<std::string_view, kNumHandParts>& HandParts();
int HandPartIndex(std::string_view name);  // -1 when unknown

}  // namespace pbdvr::grasp
