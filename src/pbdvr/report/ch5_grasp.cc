// Chapter 5 of the regenerated report: grasp recognition (section 5.3.2). Figure 5.3 (joint
// variance of the experienced users), table 5.2 (recognition rates) and table 5.3 (confusion
// matrix of the inexperienced users) on the synthetic `ch5-grasp` data set, with the thesis's
// numbers beside ours, and the ablation without the heuristic rules.

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/grasp/experiment.h"
#include "pbdvr/report/common.h"
#include "pbdvr/report/thesis_report.h"
#include "pbdvr/synth/ch5_grasp.h"

namespace pbdvr::report {
namespace {

using namespace pbdvr::grasp;

// Thesis table 5.2 (percent): experienced, inexperienced, power, 1..5, precision, 6..11.
constexpr double kThesisExperienced = 94.0, kThesisInexperienced = 82.8;
constexpr double kThesisPower = 81.5, kThesisPrecision = 84.2;
constexpr double kThesisPerGrasp[kNumGrasps] = {87.5, 87.5, 72.5,  92.5, 67.5, 77.5,
                                                90.0, 70.0, 100.0, 75.0, 92.5};
// Thesis table 5.3: misclassified trials (row true, column predicted), 40 trials per grasp.
constexpr int kThesisConfusion[kNumGrasps][kNumGrasps] = {
    {0, 3, 1, 0, 0, 1, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 3, 0, 0, 1, 0, 0, 1},
    {0, 3, 0, 0, 3, 2, 0, 0, 2, 1, 0}, {0, 0, 0, 0, 0, 3, 0, 0, 0, 0, 0},
    {0, 0, 8, 0, 0, 0, 0, 2, 0, 0, 3}, {0, 0, 9, 0, 0, 0, 0, 0, 0, 0, 0},
    {0, 1, 0, 0, 0, 0, 0, 0, 0, 3, 0}, {0, 0, 10, 1, 0, 1, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0, 10, 0, 0, 0, 0},
    {0, 0, 0, 0, 3, 0, 0, 0, 0, 0, 0}};

std::string Pct(double fraction) { return Fixed(100.0 * fraction, 1) + "%"; }
std::string ThesisPct(double percent) { return Fixed(percent, 1) + "%"; }

const RateRow& Row(const std::vector<RateRow>& rows, const std::string& name) {
  for (const auto& r : rows) {
    if (r.name == name) return r;
  }
  Fail("no rate row '{}'", name);
}

Table ConfusionTable(const std::string& caption, const ConfusionMatrix& m, bool off_only) {
  Table t;
  t.caption = caption;
  t.columns = {"true \\ predicted"};
  for (int c = 1; c <= kNumGrasps; ++c) t.columns.push_back(std::to_string(c));
  for (int r = 0; r < kNumGrasps; ++r) {
    std::vector<std::string> row = {fmt::format("{} {}", r + 1, Grasp(r + 1).title)};
    for (int c = 0; c < kNumGrasps; ++c) {
      const int v = m[r][c];
      row.push_back((off_only && r == c) || v == 0 ? std::string() : std::to_string(v));
    }
    t.AddRow(row);
  }
  return t;
}

void BuildChapter5(ThesisReport& report) {
  const uint64_t seed = report.options().random_seed;
  const synth::Ch5GraspModel model;
  const synth::Ch5GraspData data = synth::MakeCh5GraspData(model, seed);
  std::vector<std::string> experienced;
  for (const auto& s : data.subjects) {
    if (s.experienced) experienced.push_back(s.id);
  }
  const std::string source = SyntheticSource("ch5-grasp", seed);

  // Figure 5.3: mean variance of every joint over the experienced users' training postures.
  const auto variance = MeanJointVariance(data.training.postures);
  const GraspTrainOptions train_options;
  {
    std::ostringstream csv;
    CsvWriter w(csv);
    w.Row({"joint", "name", "variance_rad2", "kept"});
    for (int j = 0; j < kNumJoints; ++j) {
      const bool kept = std::sqrt(variance[j]) >= train_options.min_joint_sd_rad;
      w << (j + 1) << JointNames()[j] << variance[j] << (kept ? 1 : 0);
      w.End();
    }
    WriteFileAtomic(report.Path("ch5/fig5_3.csv"), csv.str());
  }
  const bool drawn = report.DrawFigure(
      "fig_ch5.py", {"variance", report.Path("ch5/fig5_3.csv"), report.Path("ch5/fig5_3.png"),
                     Fixed(train_options.min_joint_sd_rad * train_options.min_joint_sd_rad, 4)});

  RecognitionExperimentOptions with;
  RecognitionExperimentOptions without;
  without.use_heuristics = false;
  const auto a = RunRecognitionExperiment(with, data.training, data.test, experienced);
  const auto b = RunRecognitionExperiment(without, data.training, data.test, experienced);
  std::string dropped;
  for (int j = 0; j < kNumJoints; ++j) {
    if (!std::binary_search(a.joints.begin(), a.joints.end(), j)) {
      dropped += (dropped.empty() ? "" : ", ") + fmt::format("{} ({})", j + 1, JointNames()[j]);
    }
  }

  // Table 5.2.
  Table t52;
  t52.caption = "Table 5.2: results of grasp classification (per-grasp rows: inexperienced users)";
  t52.columns = {"case study", "thesis", "pbdvr", "pbdvr without heuristics"};
  t52.AddRow({"Experienced users", ThesisPct(kThesisExperienced), Pct(a.experienced_rate),
              Pct(b.experienced_rate)});
  t52.AddRow({"Unexperienced users", ThesisPct(kThesisInexperienced), Pct(a.inexperienced_rate),
              Pct(b.inexperienced_rate)});
  auto side = [&](const std::string& name, const std::string& label, double thesis) {
    t52.AddRow({label, ThesisPct(thesis), Pct(Row(a.inexperienced_rates, name).rate),
                Pct(Row(b.inexperienced_rates, name).rate)});
  };
  side("power", "Power Grasp", kThesisPower);
  for (int c = 1; c <= 5; ++c) {
    side(std::to_string(c), fmt::format("{} {}", c, Grasp(c).title), kThesisPerGrasp[c - 1]);
  }
  side("precision", "Precision Grasp", kThesisPrecision);
  for (int c = 6; c <= kNumGrasps; ++c) {
    side(std::to_string(c), fmt::format("{} {}", c, Grasp(c).title), kThesisPerGrasp[c - 1]);
  }
  t52.note = fmt::format(
      "pbdvr: {}; {} experienced and {} inexperienced users, 44 trials each; experienced users "
      "classified with their own training data, inexperienced users with e1's; joints dropped "
      "by the variance analysis: {}. The thesis's 82.8% is the mean of its power and precision "
      "rates; its table 5.3 pools to 82.95%.",
      source, experienced.size(), data.subjects.size() - experienced.size(),
      dropped.empty() ? "none" : dropped);
  const std::string t52_link = report.WriteTable("ch5/table5_2", t52);

  // Table 5.3, ours and the thesis's.
  Table t53 = ConfusionTable(
      "Table 5.3: confusion matrix, inexperienced users (pbdvr, with heuristics; "
      "off-diagonal entries are misclassified trials)",
      a.inexperienced_confusion, true);
  t53.note = source + "; 40 trials per grasp (10 users x 4).";
  const std::string t53_link = report.WriteTable("ch5/table5_3", t53);
  ConfusionMatrix thesis{};
  for (int r = 0; r < kNumGrasps; ++r) {
    for (int c = 0; c < kNumGrasps; ++c) thesis[r][c] = kThesisConfusion[r][c];
  }
  Table t53t = ConfusionTable("Table 5.3 as published in the thesis", thesis, true);
  t53t.note = "thesis data (table 5.3)";
  report.WriteTable("ch5/table5_3_thesis", t53t);
  Table t53n = ConfusionTable("Confusion matrix, inexperienced users, without heuristics (pbdvr)",
                              b.inexperienced_confusion, true);
  t53n.note = source;
  report.WriteTable("ch5/table5_3_no_heuristics", t53n);

  // Ablation.
  Table abl;
  abl.caption = "Ablation: recognition without the heuristic rules of table 5.1";
  abl.columns = {"users", "with heuristics", "without heuristics", "difference (points)"};
  auto abl_row = [&](const std::string& who, double x, double y) {
    abl.AddRow({who, Pct(x), Pct(y), Fixed(100 * (x - y), 1)});
  };
  abl_row("experienced", a.experienced_rate, b.experienced_rate);
  abl_row("inexperienced", a.inexperienced_rate, b.inexperienced_rate);
  const double all_a =
      (a.experienced_rate * a.experienced.size() + a.inexperienced_rate * a.inexperienced.size()) /
      (a.experienced.size() + a.inexperienced.size());
  const double all_b =
      (b.experienced_rate * b.experienced.size() + b.inexperienced_rate * b.inexperienced.size()) /
      (b.experienced.size() + b.inexperienced.size());
  abl_row("all", all_a, all_b);
  abl.note = source + "; thesis: \"the recognition rate decreased by about 20%\".";
  const std::string abl_link = report.WriteTable("ch5/ablation", abl);

  std::string page = "# Chapter 5: grasp recognition\n\n";
  page += fmt::format(
      "Data: {}. The model (datasets/README.md, \"Synthetic grasp model\") draws each trial "
      "from its grasp's prototype posture drifted toward a similar grasp; the confusions below "
      "come from that similarity, no label is ever changed. Classifier: nearest neighbour over "
      "the joints kept by the variance analysis, then the rules of table 5.1 "
      "(datasets/grasp/heuristics.json).\n\n",
      source);
  page += "## Figure 5.3: mean variance of the joint angles (experienced users)\n\n";
  page += drawn ? "![figure 5.3](fig5_3.png)\n\n" : "(figure not drawn; data in fig5_3.csv)\n\n";
  page += fmt::format(
      "Joints dropped (standard deviation below {} rad): {}. The thesis drops "
      "joints 8, 12 and 16 (middle, ring and pinky MCP).\n\n",
      train_options.min_joint_sd_rad, dropped.empty() ? "none" : dropped);
  page += "## Table 5.2\n\n" + t52.ToMarkdown() + "\n## Table 5.3\n\n" + t53.ToMarkdown() + "\n" +
          t53t.ToMarkdown() + "\n" + t53n.ToMarkdown() + "\n## Ablation\n\n" + abl.ToMarkdown();
  report.WritePage("ch5/README.md", page);

  const std::string note =
      fmt::format("inexperienced {} (thesis 82.8%), experienced {} (thesis 94%)",
                  Pct(a.inexperienced_rate), Pct(a.experienced_rate));
  report.Record({"figure 5.3", "Mean variance of the joint angles for two experienced users", true,
                 drawn ? "ch5/fig5_3.png" : "ch5/fig5_3.csv", source,
                 "dropped: " + (dropped.empty() ? std::string("none") : dropped)});
  report.Record({"table 5.2", "Results of grasp classification", true, t52_link, source, note});
  report.Record({"table 5.3", "Confusion matrix for grasp classification", true, t53_link, source,
                 "thesis matrix beside it (table5_3_thesis.md)"});
  report.Record({"ablation 5.3.2", "Grasp recognition without the heuristic rules", true, abl_link,
                 source,
                 fmt::format("{} points lower for inexperienced users (thesis: about 20)",
                             Fixed(100 * (a.inexperienced_rate - b.inexperienced_rate), 1))});
}

}  // namespace

Chapter Chapter5Grasp() { return {"Chapter 5: grasp recognition", BuildChapter5}; }

}  // namespace pbdvr::report
