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

// The thesis's eleven classes: counts[true - 1][predicted - 1]
using ConfusionMatrix = std::array<std::array<int, kNumGrasps>, kNumGrasps>;

ConfusionMatrix Confusion(const std::vector<Prediction>& predictions);

// Any taxonomy: the classes present (true or predicted, ascending) and counts[row][column]
// indexed like `labels` (rows: true class, columns: predicted class).
struct ClassConfusion {
  std::vector<int> labels;
  std::vector<std::vector<int>> counts;
};

ClassConfusion ConfusionOfPresent(const std::vector<Prediction>& predictions);

struct RateRow {
  std::string name;  // "1".."11" (the label), "power", "precision", "intermediate", "overall"
  int trials = 0;
  int correct = 0;
  double rate = 0.0;  // correct / trials (0 when no trials)
};

// One row per grasp with trials (in label order), then power, precision and overall rows
// (pooled over trials: correct / trials of that side).
std::vector<RateRow> Rates(const ConfusionMatrix& confusion);
// The same for any taxonomy: an intermediate row only when intermediate classes have trials.
std::vector<RateRow> Rates(const ClassConfusion& confusion, const Taxonomy& taxonomy);

// predictions CSV: subject,trial,label,predicted (labels or names of the taxonomy).
std::vector<Prediction> ReadPredictionsCsv(const std::string& path,
                                           const Taxonomy& taxonomy = ThesisTaxonomy());
std::string PredictionsToCsv(const std::vector<Prediction>& predictions);

}  // namespace pbdvr::grasp
