#pragma once
// Grasp mapping of thesis section 5.4.1: the Barrett hand (three fingers F1, F2 and the fixed
// thumb F3, one flexion per finger with a coupled distal joint, and the symmetric spread of F1
// and F2 about the thumb) driven by a joint-level proportional map
//   alpha = k1 theta1 (thumb IP -> F3), beta = k2 theta2 (index PIP -> F1),
//   gamma = k3 theta3 (middle PIP -> F2), eta = k4 theta4 (thumb abduction -> spread),
// clamped to the Barrett's joint limits. Grasps the Barrett cannot do are grouped after
// recognition (all prismatic precision grasps into thumb-2 finger). Gains, limits, source joints
// and groups come from a JSON file (datasets/grasp/barrett.json = DefaultBarrettConfig()).

#include <array>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "pbdvr/core/json.h"
#include "pbdvr/grasp/postures.h"

namespace pbdvr::grasp {

// The four Barrett degrees of freedom, in this order everywhere.
inline constexpr int kBarrettDofs = 4;
const std::array<std::string, kBarrettDofs>& BarrettDofNames();  // f3_thumb, f1, f2, spread

struct BarrettConfig {
  std::array<int, kBarrettDofs> source_joints{};  // glove joint index driving each dof
  std::array<double, kBarrettDofs> gains{};       // k_i (rad per rad)
  std::array<double, kBarrettDofs> lower_rad{};   // joint limits
  std::array<double, kBarrettDofs> upper_rad{};
  double distal_ratio = 1.0 / 3.0;  // coupled distal joint = ratio x flexion (BH8 outer link)
  double distal_max_rad = 48.0 * std::numbers::pi / 180.0;  // BH8 outer link range
  std::map<int, int> groups;  // recognised label -> label the Barrett executes
  std::string Check() const;
};

BarrettConfig DefaultBarrettConfig();
BarrettConfig BarrettConfigFromJson(const Json& j, const std::string& source);
BarrettConfig ReadBarrettConfig(const std::string& path);
Json BarrettConfigToJson(const BarrettConfig& config);

struct BarrettPosture {
  std::array<double, kBarrettDofs> joints_rad{};  // f3_thumb, f1, f2, spread
  std::array<bool, kBarrettDofs> clamped{};       // a limit was hit
  // Coupled distal joints of f3, f1, f2.
  std::array<double, 3> distal_rad{};
};

BarrettPosture MapToBarrett(const BarrettConfig& config, const JointAngles& glove_angles_rad);
// Distal joints for given flexions (the coupling), for preshapes.
std::array<double, 3> BarrettDistal(const BarrettConfig& config,
                                    const std::array<double, kBarrettDofs>& joints_rad);
// The label the Barrett executes for a recognised label.
int BarrettGroup(const BarrettConfig& config, int label);

// Per-user grasp database: for each (grouped) grasp label, the 4 Barrett values (the mean of
// the mapped postures of that label) and how many postures made it.
struct GraspDatabaseEntry {
  int label = 0;
  std::array<double, kBarrettDofs> joints_rad{};
  int samples = 0;
};

struct GraspDatabase {
  std::map<std::string, std::map<int, GraspDatabaseEntry>> users;  // user -> label -> entry
  // Throws pbdvr::Error naming the user and label when missing.
  const GraspDatabaseEntry& Query(const std::string& user, int label) const;
};

// Builds the database from labelled postures (label = the demonstrated or recognised grasp).
GraspDatabase BuildGraspDatabase(const BarrettConfig& config, const std::vector<Posture>& postures);
Json GraspDatabaseToJson(const GraspDatabase& db);
GraspDatabase GraspDatabaseFromJson(const Json& j, const std::string& source);

}  // namespace pbdvr::grasp
