#include "pbdvr/grasp/evaluation.h"

#include <algorithm>
#include <set>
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

ClassConfusion ConfusionOfPresent(const std::vector<Prediction>& predictions) {
  std::set<int> present;
  for (const auto& p : predictions) present.insert({p.label, p.predicted});
  ClassConfusion c;
  c.labels.assign(present.begin(), present.end());
  c.counts.assign(c.labels.size(), std::vector<int>(c.labels.size(), 0));
  auto at = [&](int label) {
    return static_cast<size_t>(std::lower_bound(c.labels.begin(), c.labels.end(), label) -
                               c.labels.begin());
  };
  for (const auto& p : predictions) ++c.counts[at(p.label)][at(p.predicted)];
  return c;
}

std::vector<RateRow> Rates(const ClassConfusion& m, const Taxonomy& taxonomy) {
  std::vector<RateRow> rows;
  RateRow power{"power"}, precision{"precision"}, intermediate{"intermediate"}, overall{"overall"};
  for (size_t i = 0; i < m.labels.size(); ++i) {
    RateRow r{std::to_string(m.labels[i])};
    for (int n : m.counts[i]) r.trials += n;
    r.correct = m.counts[i][i];
    if (r.trials == 0) continue;
    r.rate = static_cast<double>(r.correct) / r.trials;
    const std::string& type = taxonomy.Get(m.labels[i]).type;
    RateRow& side = type == "power" ? power : type == "precision" ? precision : intermediate;
    side.trials += r.trials;
    side.correct += r.correct;
    overall.trials += r.trials;
    overall.correct += r.correct;
    rows.push_back(r);
  }
  for (RateRow* r : {&power, &precision, &intermediate, &overall}) {
    if (r == &intermediate && r->trials == 0) continue;
    r->rate = r->trials ? static_cast<double>(r->correct) / r->trials : 0.0;
    rows.push_back(*r);
  }
  return rows;
}

std::vector<RateRow> Rates(const ConfusionMatrix& m) {
  ClassConfusion c;
  for (int l = 1; l <= kNumGrasps; ++l) c.labels.push_back(l);
  for (const auto& row : m) c.counts.emplace_back(row.begin(), row.end());
  return Rates(c, ThesisTaxonomy());
}

std::vector<Prediction> ReadPredictionsCsv(const std::string& path, const Taxonomy& taxonomy) {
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
    p.label = taxonomy.Parse(t.Text(r, c_label));
    if (p.label == 0) {
      t.FailAt(r, c_label,
               fmt::format("unknown grasp label '{}' (taxonomy '{}'; --grasp.taxonomy FILE for "
                           "another)",
                           t.Text(r, c_label), taxonomy.name));
    }
    p.predicted = taxonomy.Parse(t.Text(r, c_pred));
    if (p.predicted == 0) {
      t.FailAt(r, c_pred,
               fmt::format("unknown grasp label '{}' (taxonomy '{}')", t.Text(r, c_pred),
                           taxonomy.name));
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
