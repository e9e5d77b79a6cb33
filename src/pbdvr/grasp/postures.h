#pragma once
// Grasp postures: one row per grasp trial with the glove's joint angles at the grasp and,
// when known, the contacts of the hand with the object and their normals in the hand frame.
//
// CSV (datasets/README.md, "Grasp postures CSV"): header
//   subject,trial,label,<joint names of JointNames()>[,contacts[,part1,n1x,n1y,n1z,...]]
// with the joints of an 18-sensor (no DIP), 22-sensor or 23-angle (22 + index_abduction)
// CyberGlove, in any column order; label is a taxonomy label (1..11 in the thesis's) or the
// grasp's snake_case name; contacts is the number of hand elements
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
  int label = 0;  // a taxonomy label; 0 = unknown (allowed only where a label is not needed)
  JointAngles angles_rad{};  // by joint slot; slots the set lacks (PostureSet::joints) are 0
  int contacts = -1;         // number of hand elements touching; -1 = unknown
  std::vector<ContactNormal> normals;
  long source_line = 0;  // line in the CSV it was read from (0 when made in memory)
};

struct PostureSet {
  std::string source;                    // file name for error messages
  JointMask joints = kJoints22;          // the joints every posture holds
  Taxonomy taxonomy = ThesisTaxonomy();  // what the labels mean
  std::vector<Posture> postures;
};

struct PostureReadOptions {
  const Taxonomy* taxonomy = nullptr;  // labels' taxonomy (nullptr: the thesis's)
  bool require_labels = true;          // every row needs a known label
  std::string angle_units = "rad";     // rad or deg (converted to rad on reading)
  // Refuse angles that cannot be radians of a hand (glove_plausibility.h).
  bool plausibility_check = true;
};

// Reads and validates a postures CSV: the joint columns of a known glove layout, finite
// angles that pass the plausibility check, a label of the taxonomy (when require_labels),
// integer trial, contacts >= 0, normals finite and non-zero (normalised on reading) with a
// known hand part. Errors name the file, line and column.
PostureSet ReadPosturesCsv(const std::string& path, const PostureReadOptions& options);
PostureSet ParsePosturesCsv(const std::string& text, const std::string& source,
                            const PostureReadOptions& options);
PostureSet ReadPosturesCsv(const std::string& path, bool require_labels = true);
PostureSet ParsePosturesCsv(const std::string& text, const std::string& source,
                            bool require_labels = true);
// Writes the CSV text (the caller writes it atomically) with the joint columns of `joints`;
// normals slots = the largest count.
std::string PosturesToCsv(const std::vector<Posture>& postures, JointMask joints = kJoints22);

}  // namespace pbdvr::grasp
