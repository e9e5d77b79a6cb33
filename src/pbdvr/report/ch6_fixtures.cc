// Chapter 6 of the regenerated report: the evaluation of virtual fixtures. Tables 6.8 and 6.9
// are recomputed from the thesis's own published means (tables 6.2 and 6.3, entered in
// datasets/thesis/); every other table and figure comes from the synthetic experiments
// `ch6-exp1..3` (pbdvr::guidance::SimulateExperiment) run through the same analysis as real
// trials, with the thesis's numbers beside ours.

#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/guidance/analysis.h"
#include "pbdvr/guidance/fitts.h"
#include "pbdvr/guidance/peg_in_hole.h"
#include "pbdvr/guidance/simulation.h"
#include "pbdvr/report/experiments.h"
#include "pbdvr/report/thesis_report.h"
#include "pbdvr/stats/descriptive.h"

namespace pbdvr::report {
namespace {

using namespace pbdvr::guidance;

// A transcribed table of the thesis (datasets/thesis/FILE).
std::string ThesisData(const std::string& file) {
  return RepositoryFile("datasets/thesis/" + file);
}

// (experiment, fixture, id) -> column -> value, from a transcribed thesis table.
using Published = std::map<std::tuple<int, std::string, double>, std::map<std::string, double>>;

Published ReadPublished(const std::string& file) {
  const CsvTable t = ReadCsv(ThesisData(file));
  const int ce = t.RequireColumn("experiment"), cf = t.RequireColumn("fixture"),
            ci = t.RequireColumn("id");
  Published p;
  for (size_t r = 0; r < t.num_rows(); ++r) {
    auto& row = p[{static_cast<int>(t.Integer(r, ce)), CanonicalFixture(t.Text(r, cf)),
                   RoundIndex(t.Number(r, ci))}];
    for (size_t c = 0; c < t.header.size(); ++c) {
      if (static_cast<int>(c) == ce || static_cast<int>(c) == cf || static_cast<int>(c) == ci) {
        continue;
      }
      row[t.header[c]] = t.Number(r, static_cast<int>(c));
    }
  }
  return p;
}

std::string Pub(const Published& p, int e, const std::string& f, double id,
                const std::string& mean_col, const std::string& sd_col, int decimals) {
  const auto it = p.find({e, f, RoundIndex(id)});
  if (it == p.end() || !it->second.count(mean_col)) return Empty();
  std::string s = Fixed(it->second.at(mean_col), decimals);
  if (!sd_col.empty() && it->second.count(sd_col)) {
    s += " (" + Fixed(it->second.at(sd_col), decimals) + ")";
  }
  return s;
}

std::string Ours(const stats::Summary& s, int decimals) {
  if (!s.has_mean()) return Empty();
  return Fixed(s.mean, decimals) + " (" + (s.has_sd() ? Fixed(s.sd, decimals) : Empty()) + ")";
}

std::string Csv(const std::vector<std::vector<std::string>>& rows) {
  std::ostringstream ss;
  CsvWriter w(ss);
  for (const auto& r : rows) w.Row(r);
  return ss.str();
}

std::string FigureOrNote(bool drawn, const std::string& png, const std::string& csv,
                         const std::string& caption) {
  return drawn ? fmt::format("![{}]({})\n\n", caption, png)
               : fmt::format("({} not drawn; its data are in {})\n\n", caption, csv);
}

void Build(ThesisReport& report) {
  const uint64_t seed = report.options().random_seed;
  const bool quick = report.options().quick;
  std::map<int, AnalysisResult> results;
  std::map<int, int> subjects;
  for (int e : {1, 2, 3}) {
    SimulationOptions o;
    o.experiment = e;
    o.random_seed = seed;
    if (quick) o.subjects = e == 2 ? 4 : 6;
    const auto sim = SimulateExperiment(o);
    subjects[e] = o.subjects > 0 ? o.subjects : ProtocolFor(e).subjects;
    results[e] = AnalyzeTrials({}, sim.trials);
    std::ostringstream trials;
    WriteTrialsCsv(trials, sim.trials);
    WriteFileAtomic(report.Path(fmt::format("ch6/trials_exp{}.csv", e)), trials.str());
  }
  const std::string source =
      fmt::format("synthetic (pbdvr synth ch6-exp1..3, seed {}{})", seed, quick ? ", quick" : "");
  const Published times = ReadPublished("ch6_table6_2_exp1_times.csv");
  const Published times2 = ReadPublished("ch6_table6_3_exp2_times.csv");
  const Published sds = ReadPublished("ch6_table6_2_6_3_sd.csv");
  const Published errors = ReadPublished("ch6_tables6_4_6_5_6_7_error_rates.csv");
  const Published times3 = ReadPublished("ch6_table6_6_exp3_times.csv");
  std::string page =
      "# Chapter 6: evaluation of virtual fixtures\n\n"
      "Peg-in-hole trials of the three experiments of section 6.3, regenerated with pbdvr's "
      "subject performance model (datasets/README.md) on the thesis's protocol: table 6.1 "
      "populations, four successful insertions per level and fixture, random fixture order kept "
      "across levels, abort after 15 consecutive errors, at most 60 attempts; experiment 3's "
      "fixture sequence with the colour/sound split. Each cell reads mean (SD) across subjects. "
      "The model's constants were set by hand from the thesis's tables, so agreement in the "
      "no-fixture and single-fixture cells is by construction; what the chain shows is that the "
      "analysis reproduces the thesis's procedure and its qualitative findings.\n\n";

  // Table 6.1.
  {
    Table t;
    t.caption = "Table 6.1: subjects of the experiments";
    t.columns = {"experiment",          "subjects (pbdvr)", "subjects (thesis)",
                 "age range (thesis)",  "avg age (thesis)", "gender (thesis)",
                 "left-handed (thesis)"};
    const CsvTable th = ReadCsv(ThesisData("ch6_table6_1_subjects.csv"));
    for (size_t r = 0; r < th.num_rows(); ++r) {
      const int e = static_cast<int>(th.Integer(r, th.RequireColumn("experiment")));
      t.AddRow(
          {std::to_string(e), std::to_string(subjects[e]), th.Text(r, th.RequireColumn("subjects")),
           th.Text(r, th.RequireColumn("age_min")) + "-" + th.Text(r, th.RequireColumn("age_max")),
           th.Text(r, th.RequireColumn("age_mean")),
           th.Text(r, th.RequireColumn("female")) + "F, " + th.Text(r, th.RequireColumn("male")) +
               "M",
           th.Text(r, th.RequireColumn("left_handed"))});
    }
    t.note =
        "Age, gender and handedness are not part of the performance model (the thesis "
        "reports no effect of them); they are the thesis's.";
    const std::string link = report.WriteTable("ch6/table6_1", t);
    page += "## Table 6.1\n\n" + t.ToMarkdown() + "\n";
    report.Record({"table 6.1", "Summary of subject characteristics for the experiments", true,
                   link, source, "subject counts regenerated; demographics from the thesis"});
  }

  // Tables 6.2, 6.3 (times) and 6.4, 6.5 (errors), side by side with the thesis.
  auto time_table = [&](int e, const std::string& number, const Published& pub) {
    Table t;
    t.caption = fmt::format("Table {}: experiment {} completion times, s", number, e);
    t.columns = {"I_D",
                 "fixture",
                 "mean time (pbdvr)",
                 "mean time (thesis)",
                 "total time (pbdvr)",
                 "total time (thesis)",
                 "aborted tasks (pbdvr)"};
    const auto& r = results[e];
    for (double id : r.Ids(e)) {
      for (const auto& f : r.Fixtures(e)) {
        const Cell* c = r.Find(e, id, f);
        std::string mean_thesis = Pub(pub, e, f, id, "mean_time", "", 1);
        std::string total_thesis = Pub(pub, e, f, id, "total_time", "", 1);
        const std::string msd = Pub(sds, e, f, id, "mean_time_sd", "", 1);
        const std::string tsd = Pub(sds, e, f, id, "total_time_sd", "", 1);
        if (mean_thesis != Empty() && msd != Empty()) mean_thesis += " (" + msd + ")";
        if (total_thesis != Empty() && tsd != Empty()) total_thesis += " (" + tsd + ")";
        t.AddRow({Fixed(id, 2), f, Ours(c->mean_time, 1), mean_thesis, Ours(c->total_time, 1),
                  total_thesis, std::to_string(c->aborted_tasks)});
      }
    }
    t.note =
        "Mean over each subject's successful trials, then across subjects; total time "
        "adds the failed attempts before each success.";
    return t;
  };
  auto error_table = [&](int e, const std::string& number) {
    Table t;
    t.caption = fmt::format("Table {}: experiment {} error rates", number, e);
    t.columns = {"I_D", "fixture", "error rate (pbdvr)", "error rate (thesis)", "ANOVA p (pbdvr)"};
    const auto& r = results[e];
    for (double id : r.Ids(e)) {
      std::string p = Empty();
      for (const auto& a : r.anova) {
        if (a.experiment == e && a.id == id && a.measure == Measure::kErrorRate && a.anova.ok()) {
          p = Fixed(a.anova.p_value, 3);
        }
      }
      for (const auto& f : r.Fixtures(e)) {
        const Cell* c = r.Find(e, id, f);
        t.AddRow({Fixed(id, 2), f, Ours(c->error_rate, 2),
                  Pub(errors, e, f, id, "error_rate", "error_rate_sd", 2), p});
      }
    }
    t.note =
        "Failed attempts / attempts per subject, then across subjects. ANOVA: one-way "
        "across fixture types on the per-subject error rates, per difficulty.";
    return t;
  };
  const Table t62 = time_table(1, "6.2", times), t63 = time_table(2, "6.3", times2);
  const Table t64 = error_table(1, "6.4"), t65 = error_table(2, "6.5");
  Table t66;
  {
    t66.caption = "Table 6.6: experiment 3 mean completion times, s";
    t66.columns = {"I_D",
                   "fixture",
                   "mean time (pbdvr)",
                   "mean time (thesis)",
                   "total time (pbdvr)",
                   "subjects (pbdvr)"};
    const auto& r = results[3];
    for (double id : r.Ids(3)) {
      for (const auto& f : r.Fixtures(3)) {
        const Cell* c = r.Find(3, id, f);
        t66.AddRow({Fixed(id, 2), f, Ours(c->mean_time, 2),
                    Pub(times3, 3, f, id, "mean_time", "mean_time_sd", 2), Ours(c->total_time, 2),
                    std::to_string(c->subjects)});
      }
    }
    t66.note =
        "The thesis publishes no total times for experiment 3. Colour-only and "
        "sound-only cells hold half the subjects each.";
  }
  const Table t67 = error_table(3, "6.7");
  struct Entry {
    const Table* table;
    std::string stem, id, title, note;
  };
  const std::vector<Entry> tables = {
      {&t62, "table6_2", "table 6.2", "Experiment 1: completion times", ""},
      {&t63, "table6_3", "table 6.3", "Experiment 2: completion times", ""},
      {&t64, "table6_4", "table 6.4", "Experiment 1: error rates", ""},
      {&t65, "table6_5", "table 6.5", "Experiment 2: error rates", ""},
      {&t66, "table6_6", "table 6.6", "Experiment 3: mean completion times", ""},
      {&t67, "table6_7", "table 6.7", "Experiment 3: error rates", ""}};
  for (const auto& entry : tables) {
    const std::string link = report.WriteTable("ch6/" + entry.stem, *entry.table);
    page += "## " + entry.table->caption + "\n\n" + entry.table->ToMarkdown() + "\n";
    report.Record({entry.id, entry.title, true, link, source, "thesis numbers beside ours"});
  }

  // Tables 6.8 and 6.9 from the thesis's own means.
  {
    auto rows = ReadSummaryCsv(ThesisData("ch6_table6_2_exp1_times.csv"));
    const auto exp2 = ReadSummaryCsv(ThesisData("ch6_table6_3_exp2_times.csv"));
    rows.insert(rows.end(), exp2.begin(), exp2.end());
    FittsOptions fo;
    fo.max_id = 6.81;
    const FittsResult from_thesis = FitFitts(fo, rows);
    const FittsResult from_synth = [&] {
      std::vector<SummaryRow> s;
      for (int e : {1, 2}) {
        const auto part = SummaryFromAnalysis(results[e]);
        s.insert(s.end(), part.begin(), part.end());
      }
      return FitFitts(fo, s);
    }();
    const CsvTable pub = ReadCsv(ThesisData("ch6_tables6_8_6_9_fitts.csv"));
    for (const auto& [measure, number, title] :
         {std::tuple{std::string("mean_time"), std::string("6.8"),
                     std::string("Linear regression analysis for the mean completion time")},
          std::tuple{std::string("total_time"), std::string("6.9"),
                     std::string("Linear regression analysis for the total completion time")}}) {
      Table t;
      t.caption = fmt::format("Table {}: {} (T = a + b I_D, I_D <= 6.81)", number, title);
      t.columns = {"experiment",
                   "fixture",
                   "b (thesis)",
                   "b (from thesis means)",
                   "b range under rounding",
                   "a (thesis)",
                   "a (from thesis means)",
                   "a range under rounding",
                   "r2 (thesis)",
                   "r2 (from thesis means)",
                   "r2 range under rounding",
                   "b (pbdvr synthetic)",
                   "a (pbdvr synthetic)",
                   "r2 (pbdvr synthetic)"};
      for (size_t i = 0; i < pub.num_rows(); ++i) {
        if (pub.Text(i, pub.RequireColumn("measure")) != measure) continue;
        const int e = static_cast<int>(pub.Integer(i, pub.RequireColumn("experiment")));
        const std::string f = pub.Text(i, pub.RequireColumn("fixture"));
        const FittsRow* ours = nullptr;
        const FittsRow* synth = nullptr;
        for (const auto& r : from_thesis.rows) {
          if (r.experiment == e && r.fixture == f && r.measure == measure) ours = &r;
        }
        for (const auto& r : from_synth.rows) {
          if (r.experiment == e && r.fixture == f && r.measure == measure) synth = &r;
        }
        if (!ours || !ours->fit.ok()) Fail("internal: no Fitts fit for {} {}", e, f);
        const RoundingRange range = FitRangeUnderRounding(ours->ids, ours->times_s, 0.05);
        const bool sok = synth && synth->fit.ok();
        t.AddRow({std::to_string(e), f, pub.Text(i, pub.RequireColumn("b")),
                  Fixed(ours->fit.slope, 2),
                  Fixed(range.b_low, 2) + " to " + Fixed(range.b_high, 2),
                  pub.Text(i, pub.RequireColumn("a")), Fixed(ours->fit.intercept, 2),
                  Fixed(range.a_low, 2) + " to " + Fixed(range.a_high, 2),
                  pub.Text(i, pub.RequireColumn("r2")), Fixed(ours->fit.r2, 2),
                  Fixed(range.r2_low, 2) + " to " + Fixed(range.r2_high, 2),
                  sok ? Fixed(synth->fit.slope, 2) : Empty(),
                  sok ? Fixed(synth->fit.intercept, 2) : Empty(),
                  sok ? Fixed(synth->fit.r2, 2) : Empty()});
      }
      t.note =
          "\"From thesis means\": `pbdvr fixtures fitts --max-id 6.81` on tables 6.2 and 6.3 as "
          "published (datasets/thesis/). The published means are rounded to 0.1 s; the ranges "
          "are what b, a and r2 can be for means anywhere within +-0.05 s of the printed ones "
          "(the thesis fitted its unrounded means). Experiment 2's levels all have I_D <= 6.81.";
      const std::string stem = number == "6.8" ? "table6_8" : "table6_9";
      const std::string link = report.WriteTable("ch6/" + stem, t);
      page += "## " + t.caption + "\n\n" + t.ToMarkdown() + "\n";
      report.Record({"table " + number, title, true, link,
                     "thesis data (tables 6.2, 6.3) and synthetic",
                     "every published coefficient inside our rounding range"});
    }
    WriteFileAtomic(report.Path("ch6/fitts_from_thesis_means.csv"), FittsCsv(from_thesis));
    WriteFileAtomic(report.Path("ch6/fitts_synthetic.csv"), FittsCsv(from_synth));
  }

  // Figure data and figures.
  auto ci_half = [](const stats::Summary& s) {
    return s.has_sd() ? stats::StudentTQuantile(0.975, s.n - 1) * s.sd / std::sqrt(s.n) : 0.0;
  };
  std::vector<std::vector<std::string>> cells = {{"experiment", "id", "fixture", "mean_time",
                                                  "mean_time_ci", "total_time", "total_time_ci",
                                                  "thesis_mean_time", "thesis_total_time"}};
  for (int e : {1, 2, 3}) {
    const auto& r = results[e];
    for (const auto& c : r.cells) {
      if (!c.mean_time.has_mean() || !c.total_time.has_mean()) continue;
      const Published& pub = e == 1 ? times : e == 2 ? times2 : times3;
      const auto it = pub.find({e, c.fixture, RoundIndex(c.id)});
      auto thesis = [&](const char* col) {
        return it != pub.end() && it->second.count(col) ? FormatNumber(it->second.at(col))
                                                        : std::string();
      };
      cells.push_back({std::to_string(e), FormatNumber(c.id), c.fixture,
                       FormatNumber(c.mean_time.mean), FormatNumber(ci_half(c.mean_time)),
                       FormatNumber(c.total_time.mean), FormatNumber(ci_half(c.total_time)),
                       thesis("mean_time"), thesis("total_time")});
    }
  }
  WriteFileAtomic(report.Path("ch6/fig_cells.csv"), Csv(cells));
  std::vector<std::vector<std::string>> improvement = {
      {"experiment", "id", "fixture", "n", "improvement", "ci_low", "ci_high"}};
  for (const auto& i : results[1].improvements) {
    if (std::abs(i.id - 5.81) > 1e-9 || !i.ci.valid) continue;
    improvement.push_back({"1", FormatNumber(i.id), i.fixture, std::to_string(i.n),
                           FormatNumber(i.ci.mean), FormatNumber(i.ci.lower()),
                           FormatNumber(i.ci.upper())});
  }
  WriteFileAtomic(report.Path("ch6/fig6_5.csv"), Csv(improvement));
  std::vector<std::vector<std::string>> best = {{"id", "fixture", "subjects"}};
  {
    std::map<std::pair<double, int>, std::pair<std::string, int>> counts;
    for (const auto& c : results[1].cells) counts[{c.id, FixtureOrder(c.fixture)}] = {c.fixture, 0};
    for (const auto& b : results[1].best) ++counts[{b.id, FixtureOrder(b.fixture)}].second;
    for (const auto& [k, v] : counts) {
      best.push_back({FormatNumber(k.first), v.first, std::to_string(v.second)});
    }
  }
  WriteFileAtomic(report.Path("ch6/fig6_6.csv"), Csv(best));

  struct Figure {
    std::string id, title, kind, stem, note;
  };
  const std::vector<Figure> figures = {
      {"figure 6.4", "Completion time for experiment 1, tasks with I_D <= 6.81", "fig6_4", "fig6_4",
       "thesis means drawn as markers"},
      {"figure 6.5", "Relative improvement in mean time, experiment 1, I_D = 5.81", "fig6_5",
       "fig6_5", "95% t intervals over subjects"},
      {"figure 6.6", "Feedback type with the best mean completion time per subject", "fig6_6",
       "fig6_6", "counts of subjects per level"},
      {"figure 6.7", "Mean completion times of experiments 1 and 2", "fig6_7", "fig6_7",
       "thesis means dashed"},
      {"figure 6.8", "Mean completion time for experiment 3", "fig6_8", "fig6_8",
       "95% t intervals; thesis means as markers"}};
  page += "## Figures\n\n";
  for (const auto& f : figures) {
    const std::string data = f.kind == "fig6_5"   ? "ch6/fig6_5.csv"
                             : f.kind == "fig6_6" ? "ch6/fig6_6.csv"
                                                  : "ch6/fig_cells.csv";
    const bool drawn = report.DrawFigure(
        "fig_ch6.py", {f.kind, report.Path(data), report.Path("ch6/" + f.stem + ".png")});
    page += "### " + f.id + ": " + f.title + "\n\n" +
            FigureOrNote(drawn, f.stem + ".png", data.substr(4), f.id);
    report.Record({f.id, f.title, true, drawn ? "ch6/" + f.stem + ".png" : data, source, f.note});
  }
  page +=
      "### Figure 6.9: users' marks\n\nNothing to regenerate: figure 6.9 shows the marks "
      "(-10 to 10) that the thesis's subjects gave each fixture in a questionnaire (colour 7.45 "
      "in experiment 1 and 9 in experiment 2, sound about one point less). These are opinions of "
      "the real participants, not a quantity any model of task performance produces, and the "
      "thesis publishes only the two numbers quoted above.\n";
  report.Record({"figure 6.9", "Users' marks for experiments 1 and 2", false, "", "",
                 "questionnaire marks of the real subjects: nothing to regenerate"});
  report.WritePage("ch6/README.md", page);
}

}  // namespace

Chapter Ch6FixturesChapter() { return {"Chapter 6: evaluation of virtual fixtures", Build}; }

}  // namespace pbdvr::report
