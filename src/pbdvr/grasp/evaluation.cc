#include "pbdvr/grasp/evaluation.h"

#include <sstream>

#include <fmt/format.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"

namespace pbdvr::grasp {

ConfusionMatrix Confusion(const std::vector<Prediction>& predictions) {
  ConfusionMatrix m{};
  for (const auto& p : predictions) {
    const GraspInfo& t = Grasp(p.label);
    const GraspInfo& q = Grasp(p.predicted);
    ++m[static_cast<size_t>(t.label - 1)][static_cast<size_t>(q.label - 1)];
  }
  return m;
}

std::vector<RateRow> Rates(const ConfusionMatrix& m) {
  std::vector<RateRow> rows;
  RateRow power{"power"}, precision{"precision"}, overall{"overall"};
  for (int c = 1; c <= kNumGrasps; ++c) {
    RateRow r{std::to_string(c)};
    for (int q = 0; q < kNumGrasps; ++q)
      r.trials += m[static_cast<size_t>(c - 1)][static_cast<size_t>(q)];
    r.correct = m[static_cast<size_t>(c - 1)][static_cast<size_t>(c - 1)];
    if (r.trials == 0) continue;
    r.rate = static_cast<double>(r.correct) / r.trials;
    RateRow& side = Grasp(c).power ? power : precision;
    side.trials += r.trials;
    side.correct += r.correct;
    overall.trials += r.trials;
    overall.correct += r.correct;
    rows.push_back(r);
  }
  for (RateRow* r : {&power, &precision, &overall}) {
    r->rate = r->trials ? static_cast<double>(r->correct) / r->trials : 0.0;
    rows.push_back(*r);
  }
  return rows;
}

std::vector<Prediction> ReadPredictionsCsv(const std::string& path) {
  const CsvTable t = ReadCsv(path);
  const int c_subject = t.RequireColumn("subject");
  const int c_trial = t.RequireColumn("trial");
  const int c_label = t.RequireColumn("label");
  const int c_pred = t.RequireColumn("predicted");
  if (t.num_rows() == 0) Fail("{}: no prediction rows", path);
  std::vector<Prediction> out;
  for (size_t r = 0; r < t.num_rows(); ++r) {
    Prediction p;
    p.subject = t.Text(r, c_subject);
    const int64_t trial = t.Integer(r, c_trial);
    if (trial < 0 || trial > 1000000) t.FailAt(r, c_trial, "trial out of range");
    p.trial = static_cast<int>(trial);
    p.label = ParseGraspLabel(t.Text(r, c_label));
    if (p.label == 0)
      t.FailAt(r, c_label, fmt::format("unknown grasp label '{}'", t.Text(r, c_label)));
    p.predicted = ParseGraspLabel(t.Text(r, c_pred));
    if (p.predicted == 0) {
      t.FailAt(r, c_pred, fmt::format("unknown grasp label '{}'", t.Text(r, c_pred)));
    }
    out.push_back(p);
  }
  return out;
}

std::string PredictionsToCsv(const std::vector<Prediction>& predictions) {
  std::ostringstream out;
  CsvWriter w(out);
  w.Row({"subject", "trial", "label", "predicted"});
  for (const auto& p : predictions) {
    w << p.subject << p.trial << p.label << p.predicted;
    w.End();
  }
  return out.str();
}

}  // namespace pbdvr::grasp
