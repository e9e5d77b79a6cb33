#pragma once
// Evaluation as in thesis section 5.3.2: the confusion matrix (table 5.3: rows the true grasp,
// columns the predicted one) and the recognition rates (table 5.2: per grasp, power side,
// precision side, overall).

#include <array>
#include <string>
#include <vector>

#include "pbdvr/grasp/classifier.h"
#include "pbdvr/grasp/taxonomy.h"

namespace pbdvr::grasp {

// counts[true - 1][predicted - 1]
using ConfusionMatrix = std::array<std::array<int, kNumGrasps>, kNumGrasps>;

ConfusionMatrix Confusion(const std::vector<Prediction>& predictions);

struct RateRow {
  std::string name;  // "1".."11", "power", "precision", "overall"
  int trials = 0;
  int correct = 0;
  double rate = 0.0;  // correct / trials (0 when no trials)
};

// One row per grasp with trials (in label order), then power, precision and overall rows
// (pooled over trials: correct / trials of that side).
std::vector<RateRow> Rates(const ConfusionMatrix& confusion);

// predictions CSV: subject,trial,label,predicted (labels 1..11 or names).
std::vector<Prediction> ReadPredictionsCsv(const std::string& path);
std::string PredictionsToCsv(const std::vector<Prediction>& predictions);

}  // namespace pbdvr::grasp
