#pragma once
// Grasp postures: one row per grasp trial with the glove's 22 joint angles at the grasp and,
// when known, the contacts of the hand with the object and their normals in the hand frame.
//
// CSV (datasets/README.md, "Grasp postures CSV"): header
//   subject,trial,label,<22 joint names of JointNames()>[,contacts[,part1,n1x,n1y,n1z,...]]
// label is 1..11 or the grasp's snake_case name; contacts is the number of hand elements
// touching the object (empty = unknown); part<i>/n<i>* are the hand element and the unit
// contact normal (pointing out of the object) of contact i, empty for unused slots.
// Hand frame = the hand model's palm frame (hand/hand_model.h): x from the wrist toward the
// middle finger, y toward the thumb, z out of the back of the hand (grasped objects sit at -z).

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/grasp/taxonomy.h"

namespace pbdvr::grasp {

struct ContactNormal {
  std::string part;                                        // a HandParts() name
  Eigen::Vector3d normal_hand = Eigen::Vector3d::UnitZ();  // unit, hand frame
};

struct Posture {
  std::string subject;
  int trial = 0;
  int label = 0;  // 1..11; 0 = unknown (allowed only where a label is not needed)
  std::array<double, kNumJoints> angles_rad{};
  int contacts = -1;  // number of hand elements touching; -1 = unknown
  std::vector<ContactNormal> normals;
  long source_line = 0;  // line in the CSV it was read from (0 when made in memory)
};

struct PostureSet {
  std::string source;  // file name for error messages
  std::vector<Posture> postures;
};

// Reads and validates a postures CSV: every joint column present, finite angles, a known label
// (when require_labels), integer trial, contacts >= 0, normals finite and non-zero (normalised
// on reading) with a known hand part. Errors name the file, line and column.
PostureSet ReadPosturesCsv(const std::string& path, bool require_labels = true);
PostureSet ParsePosturesCsv(const std::string& text, const std::string& source,
                            bool require_labels = true);
// Writes the CSV text (the caller writes it atomically); normals slots = the largest count.
std::string PosturesToCsv(const std::vector<Posture>& postures);

}  // namespace pbdvr::grasp
