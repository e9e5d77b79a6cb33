#pragma once
// `ch5-grasp`: the synthetic grasp-recognition data set of thesis section 5.3.2 (model
// documented in datasets/README.md, "Synthetic grasp model").
//
// Subjects: two experienced (e1 male, e2 female) and ten inexperienced (s01..s10, five male,
// five female). Each performs the 11 grasps 4 times in random order (44 trials); the experienced
// ones also give 10 training repetitions per grasp.
//
// Posture model. Every grasp c has a prototype posture P_c (22 joints, rad). A subject drifts
// from P_c toward a similar grasp n (a habit of that subject for that grasp, n drawn with
// probability proportional to exp(-|P_n - P_c| / similarity_scale_rad)); the drift has a
// size (rad, in joint space) made of a habitual part |N(0, habit_sd)| and a per-trial part
// N(0, trial_sd). With fraction lambda = drift / |P_n - P_c| (at most 0.95) a trial is
//   q = (1 - lambda) P_c + lambda P_n + o_subject + e,  o ~ N(0, offset_sd^2 I), e ~ N(0,
//   noise_sd^2 I)
// so the grasps that get confused are the ones whose postures are alike.
// Contact model. The object (and so the contact pattern) follows the intended grasp until the
// drift is large: mu = clamp((lambda - contact_lambda_on) / (contact_lambda_full -
// contact_lambda_on), 0, 1). Each hand part touches with probability (1 - mu)[part in c] +
// mu [part in n], then misses with miss_probability or (not touching) collides by VR
// interpenetration with extra_probability; its normal is the mu-blend of the two grasps'
// nominal normals (hand frame) turned by N(0, normal_noise_deg) per axis. Nominal contacts
// follow each grasp's opposition type: palm opposition for the wraps, side opposition for the
// lateral pinch, pad opposition with 2 or 3 virtual fingers for the precision grasps.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pbdvr/grasp/postures.h"

namespace pbdvr::synth {

struct GraspSkill {
  double habit_sd_rad = 0.0;       // habitual drift toward a similar grasp (joint-space norm)
  double trial_sd_rad = 0.0;       // per-trial drift jitter
  double offset_sd_rad = 0.0;      // per-subject offset of every joint (calibration, hand shape)
  double noise_sd_rad = 0.0;       // per-trial noise of every joint
  double extra_probability = 0.0;  // a non-touching part collides (VR interpenetration)
  double miss_probability = 0.0;   // a touching part misses the object
  double normal_noise_deg = 0.0;   // per-axis noise of contact normals
};

struct Ch5GraspModel {
  GraspSkill experienced{0.15, 0.08, 0.02, 0.05, 0.02, 0.02, 6.0};
  GraspSkill inexperienced{0.30, 0.12, 0.05, 0.05, 0.06, 0.06, 12.0};
  double similarity_scale_rad = 0.2;  // neighbour choice: weight exp(-distance / this)
  double contact_lambda_on = 0.8;     // contacts start to follow the neighbour grasp
  double contact_lambda_full = 1.0;   // contacts are the neighbour grasp's
  int trials_per_grasp = 4;
  int training_repetitions = 10;
};

struct GraspSubject {
  std::string id;
  bool experienced = false;
  std::string sex;  // "male" / "female"
};

struct Ch5GraspData {
  std::vector<GraspSubject> subjects;
  grasp::PostureSet training;  // experienced users' repetitions (10 per grasp)
  grasp::PostureSet test;      // every subject's 44 trials in random order
};

// Prototype postures P_1..P_11 (index label - 1).
const std::array<std::array<double, grasp::kNumJoints>, grasp::kNumGrasps>& GraspPrototypes();

Ch5GraspData MakeCh5GraspData(const Ch5GraspModel& model, uint64_t seed);

// A short session of subject e1 demonstrating two grasps as in figures 5.9-5.12 (thumb-2
// finger on a cylinder, tripod on a sphere): approach paths, glove, contacts, grasp events
// labelled with the grasp ({"label": L, "trial": k}).
void WriteCh5GraspDemoSession(const std::string& path, uint64_t seed);

}  // namespace pbdvr::synth
