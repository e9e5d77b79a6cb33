#pragma once
// Experiment 5.3.2: experienced users classified with their own training data, inexperienced
// users with one expert's; rates per group, the inexperienced users' confusion matrix and
// rates (tables 5.2 and 5.3), with and without the heuristics.

#include <string>
#include <vector>

#include "pbdvr/grasp/classifier.h"
#include "pbdvr/grasp/evaluation.h"

namespace pbdvr::grasp {

struct RecognitionExperimentOptions {
  GraspTrainOptions train;                      // features, patterns
  std::string expert_for_inexperienced = "e1";  // whose training data the others use
  bool use_heuristics = true;
};

struct RecognitionExperimentResult {
  std::vector<Prediction> experienced, inexperienced;
  double experienced_rate = 0.0, inexperienced_rate = 0.0;
  ConfusionMatrix inexperienced_confusion{};
  std::vector<RateRow> inexperienced_rates;
  std::vector<int> joints;  // joints the expert's model kept
  std::string summary;
};

// `training` holds the experienced users' repetitions (subject = user), `test` every user's
// trials; `experienced` names the experienced users (each needs training postures).
RecognitionExperimentResult RunRecognitionExperiment(const RecognitionExperimentOptions& options,
                                                     const PostureSet& training,
                                                     const PostureSet& test,
                                                     const std::vector<std::string>& experienced);

}  // namespace pbdvr::grasp
