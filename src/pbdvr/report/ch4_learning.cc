// Chapter 4, trajectory learning (thesis section 4.4, experiments 4 and 5): table 4.1, figures
// 4.12, 4.13 and 4.15, and the experiment-5 rejection statistics per HMM mode. Data are
// synthetic (pbdvr synth ch4-exp4 / ch4-exp5, documented in src/pbdvr/synth/ch4_learning.h).

#include <chrono>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/core/random.h"
#include "pbdvr/report/common.h"
#include "pbdvr/report/experiments.h"
#include "pbdvr/report/thesis_report.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/synth/ch4_learning.h"
#include "pbdvr/traj/learn.h"

namespace pbdvr::report {
namespace {

// Thesis table 4.1: (cluster, trajectory, log probability), in the thesis's order.
struct ThesisRow {
  int cluster, trajectory;
  double loglik;
};
constexpr ThesisRow kThesisTable41[] = {
    {1, 10, -180.253}, {1, 12, -185.522}, {1, 6, -199.228}, {1, 1, -203.882},
    {1, 8, -214.307},  {2, 11, -152.138}, {2, 5, -213.171}, {2, 2, -231.993},
    {3, 3, -118.992},  {3, 7, -192.809},  {3, 4, -200.911}, {3, 9, -203.675},
};
constexpr double kThesisExp5RejectionRate = 0.94;
constexpr int kThesisExp5Repetitions = 1000;

// Points of the demonstrations and samples of each fitted curve, for the path figures.
void WritePathCsvs(ThesisReport& report, const std::string& stem, const traj::LearnResult& r) {
  std::ostringstream points, curves;
  CsvWriter p(points), c(curves);
  p.Row({"cluster", "demo", "selected", "x", "y", "z"});
  c.Row({"cluster", "x", "y", "z"});
  for (const auto& sel : r.selection.clusters) {
    for (size_t k = 0; k < sel.members.size(); ++k) {
      const Eigen::MatrixXd& m = r.clusters.filtered[sel.members[k]];
      for (Eigen::Index row = 0; row < m.rows(); ++row) {
        p << sel.cluster << r.clusters.demo_names[sel.members[k]] << (sel.selected[k] ? 1 : 0)
          << m(row, 0) << m(row, 1) << m(row, 2);
        p.End();
      }
    }
  }
  for (const auto& t : r.trajectories) {
    if (!t.fitted) continue;
    for (int s = 0; s <= 200; ++s) {
      const Eigen::Vector3d x = t.fit.curve.Evaluate(s / 200.0);
      c << t.cluster << x.x() << x.y() << x.z();
      c.End();
    }
  }
  WriteFileAtomic(report.Path(stem + "_points.csv"), points.str());
  WriteFileAtomic(report.Path(stem + "_curves.csv"), curves.str());
}

// The path figure <stem>.png of a learn result (its CSVs beside it); returns what the index
// links to: the picture, or the points when it was not drawn.
std::string PathFigure(ThesisReport& report, const std::string& stem, const traj::LearnResult& r,
                       const std::string& title) {
  WritePathCsvs(report, stem, r);
  const bool drawn =
      report.DrawFigure("fig_ch4_learning.py",
                        {"paths", report.Path(stem + "_points.csv"),
                         report.Path(stem + "_curves.csv"), report.Path(stem + ".png"), title});
  return stem + (drawn ? ".png" : "_points.csv");
}

// Figure 4.13 in the viewer: the learn output folder as `pbdvr learn` writes it and the
// demonstrations CSV, in a scratch folder removed when done.
std::string ViewerFigure413(ThesisReport& report, const std::vector<session::Demonstration>& demos,
                            const traj::LearnResult& r) {
  const ScratchDir scratch("ch4-learn-view", report.options().random_seed);
  ViewerFigure f;
  f.stem = "ch4_learning/viewer_figure_4_13";
  f.thesis = "figure 4.13";
  f.title = "Experiment 4: demonstrations by cluster (rejected dashed) and the NURBS of each";
  f.beside = "ch4_learning/figure_4_13.png";
  const std::string learned = scratch.Path("learned");
  {
    AtomicDir dir(learned);
    traj::WriteLearnOutputs(dir, r);
    dir.Commit();
  }
  const std::string csv = scratch.Path("demos.csv");
  session::WriteDemonstrationsCsv(csv, demos, r.clusters.label_names);
  f.inputs = {learned, csv};
  return report.DrawViewerFigure(std::move(f));
}

void Experiment4(ThesisReport& report, std::string& page) {
  const uint64_t seed = report.options().random_seed;
  traj::LearnOptions options = ExperimentLearn("ch4-exp4", "learn ");
  options.clustering.random_seed = seed;
  options.ApplySeed();
  const auto demos = synth::Ch4Exp4Demos(seed);
  const traj::LearnResult r = traj::RunLearn(options, demos);
  const std::string dir = "ch4_learning/";

  Table t;
  t.caption = "Table 4.1: results of trajectory clustering for experiment 4";
  t.columns = {"cluster",  "trajectory",        "log probability",
               "selected", "thesis trajectory", "thesis log probability"};
  std::vector<const ThesisRow*> thesis_rows;
  for (const auto& row : kThesisTable41) thesis_rows.push_back(&row);
  for (const auto& c : r.selection.clusters) {
    std::vector<const ThesisRow*> th;
    for (const auto* row : thesis_rows) {
      if (row->cluster == c.cluster) th.push_back(row);
    }
    const size_t n = std::max(c.members.size(), th.size());
    for (size_t k = 0; k < n; ++k) {
      std::vector<std::string> cells(6, Empty());
      if (k == 0) cells[0] = std::to_string(c.cluster);
      if (k < c.members.size()) {
        cells[1] = r.clusters.demo_names[c.members[k]];
        if (c.trained) cells[2] = Fixed(c.loglik[k], 3);
        cells[3] = c.selected[k] ? "yes" : "no";
      }
      if (k < th.size()) {
        cells[4] = std::to_string(th[k]->trajectory);
        cells[5] = Fixed(th[k]->loglik, 3);
      }
      t.AddRow(cells);
    }
  }
  std::string sizes;
  for (const auto& c : r.selection.clusters) {
    sizes += (sizes.empty() ? "" : ", ") + std::to_string(c.members.size());
  }
  t.note = fmt::format(
      "Ours: {}; clusters of {} (thesis: 5, 3, 4), Q = {}, M = {}, L = {}, mode {}, n = {}. "
      "Thesis columns: the published table 4.1. Log probabilities are not comparable in value: "
      "they depend on the data, the codebook and the emission densities.",
      SyntheticSource("ch4-exp4", seed), sizes, options.features.hmm.num_states,
      options.features.hmm.num_mixtures, options.features.vq.codebook_size,
      traj::ToString(options.select.mode), options.select.num_selected);
  const std::string table_md = report.WriteTable(dir + "table_4_1", t);
  report.Record({"table 4.1", "Results of trajectory clustering for experiment 4", true, table_md,
                 SyntheticSource("ch4-exp4", seed),
                 fmt::format("clusters of {} (thesis 5, 3, 4)", sizes)});

  // Figure 4.12: total log-likelihood per Baum-Welch iteration.
  std::ostringstream conv;
  CsvWriter cw(conv);
  cw.Row({"cluster", "iteration", "loglik"});
  std::string iterations;
  for (const auto& c : r.selection.clusters) {
    for (size_t k = 0; k < c.convergence.size(); ++k) {
      cw << c.cluster << k << c.convergence[k];
      cw.End();
    }
    iterations += (iterations.empty() ? "" : ", ") + std::to_string(c.iterations);
  }
  WriteFileAtomic(report.Path(dir + "figure_4_12.csv"), conv.str());
  const bool fig12 = report.DrawFigure(
      "fig_ch4_learning.py",
      {"convergence", report.Path(dir + "figure_4_12.csv"), report.Path(dir + "figure_4_12.png")});
  report.Record({"figure 4.12", "Iteration convergence graph for experiment 4", true,
                 dir + (fig12 ? "figure_4_12.png" : "figure_4_12.csv"),
                 SyntheticSource("ch4-exp4", seed),
                 fmt::format("Baum-Welch iterations per cluster: {} (thesis: 4)", iterations)});

  // Figure 4.13: the demonstrations and one NURBS per cluster.
  const std::string link13 = PathFigure(report, dir + "figure_4_13", r,
                                        "Experiment 4: demonstrations and NURBS per cluster");
  std::string fits;
  for (const auto& tr : r.trajectories) {
    fits += fmt::format("{}cluster {}: {} control points, max error {:.1f} mm",
                        fits.empty() ? "" : "; ", tr.cluster, tr.fit.num_control_points,
                        1e3 * tr.fit.max_error_m);
  }
  report.Record({"figure 4.13", "NURBS curves and sampled points for experiment 4", true, link13,
                 SyntheticSource("ch4-exp4", seed), fits});

  page += fmt::format(
      "## Experiment 4: clustering and selection\n\n"
      "Twelve synthetic demonstrations of 159 samples on three routes around a box and a "
      "cylinder ({}). Pipeline: {}; {}.\n\n"
      "- [Table 4.1](table_4_1.md) (our selection beside the thesis's published values)\n"
      "- Figure 4.12: ![convergence](figure_4_12.png) (data: figure_4_12.csv). Baum-Welch "
      "iterations per cluster: {} (thesis: converged in 4).\n"
      "- Figure 4.13: ![paths](figure_4_13.png) (data: figure_4_13_points.csv, "
      "figure_4_13_curves.csv). {}.\n\n",
      SyntheticSource("ch4-exp4", seed), r.clusters.summary, r.selection.summary, iterations, fits);
  page += ViewerFigure413(report, demos, r);
}

// Whether demo `wiggly` is among the rejected (not selected) demonstrations of a selection.
bool Rejected(const traj::SelectionResult& r, int wiggly) {
  for (const auto& c : r.clusters) {
    for (size_t k = 0; k < c.members.size(); ++k) {
      if (c.members[k] == wiggly && !c.selected[k]) return true;
    }
  }
  return false;
}

int WigglyIndex(const traj::ClusterStageResult& clusters) {
  for (size_t i = 0; i < clusters.demo_names.size(); ++i) {
    if (clusters.demo_names[i] == "5") return static_cast<int>(i);
  }
  Fail("ch4-exp5: no demonstration 5");
}

// Share of repetitions in which demo 5 (the wiggly one) is not among the n selected. The
// repetitions run in parallel, each into its own slot (same counts for any --threads).
struct Rejection {
  std::string mode;
  std::string generator;  // route study: how demo 5's wiggles were drawn
  std::string seeds;      // route study: the data seeds ("1..25")
  int repetitions = 0, rejected = 0;
  int strong_runs = 0, strong_rejected = 0;  // route study: runs whose demo 5 drew >= 3 wiggles
  double seconds = 0.0;                      // wall time, for the untracked timing file only
};

Rejection RepeatSelection(const traj::LearnOptions& settings, const std::string& mode,
                          const traj::ClusterStageResult& clusters, uint64_t seed,
                          int repetitions) {
  Rejection out;
  out.mode = mode;
  out.repetitions = repetitions;
  const auto t0 = std::chrono::steady_clock::now();
  traj::SelectionOptions select = settings.select;
  select.mode = FromName(mode, traj::kSelectionModeNames).value();
  const int wiggly = WigglyIndex(clusters);
  std::vector<char> rejected(static_cast<size_t>(repetitions), 0);
  ParallelFor(rejected.size(), [&](size_t rep) {
    traj::FeatureOptions f = settings.features;
    const uint64_t s = Rng::DeriveU64(seed, rep);
    f.vq.random_seed = s;
    f.hmm.random_seed = s;
    rejected[rep] = Rejected(
        traj::SelectConsistent(select, f, clusters.equalized, clusters.clustering.labels), wiggly);
  });
  for (char r : rejected) out.rejected += r;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

// The same question over route shapes the generator was not designed on (ch4-exp5 is route B):
// routes A, B, C and random routes, each with the data seeds first_seed .. first_seed + seeds -
// 1; one selection per (route, seed), all five demos in one cluster (as in the thesis's run),
// seeds of k-means and Baum-Welch = the data seed. Demo 5's wiggles: at least `min_wiggles` (0: the
// plain Poisson process, the generator before issue 14; synth::kCh4Exp5MinWiggles: ch4-exp5's).
struct RouteStudy {
  int shapes = 0, seeds = 0, min_wiggles = 0, first_seed = 1;
  std::vector<std::vector<traj::ClusterStageResult>> data;  // [shape][seed - first_seed]
  std::vector<std::vector<int>> wiggles;                    // of demo 5, [shape][same]
};

RouteStudy MakeRouteStudy(const traj::LearnOptions& settings, int shapes, int seeds,
                          int min_wiggles, int first_seed = 1) {
  RouteStudy study;
  study.shapes = shapes;
  study.seeds = seeds;
  study.min_wiggles = min_wiggles;
  study.first_seed = first_seed;
  study.data.resize(static_cast<size_t>(shapes));
  study.wiggles.resize(static_cast<size_t>(shapes));
  for (int shape = 0; shape < shapes; ++shape) {
    for (int seed = first_seed; seed < first_seed + seeds; ++seed) {
      study.wiggles[static_cast<size_t>(shape)].push_back(synth::Ch4Exp5Wiggles(
          static_cast<uint64_t>(seed), synth::Ch4RouteShape(shape), min_wiggles));
      traj::ClusterStageOptions co = settings.clustering;
      co.random_seed = static_cast<uint64_t>(seed);
      co.ApplySeed();
      study.data[static_cast<size_t>(shape)].push_back(traj::RunClusterStage(
          co, synth::Ch4Exp5DemosOnRoute(static_cast<uint64_t>(seed), synth::Ch4RouteShape(shape),
                                         min_wiggles)));
    }
  }
  return study;
}

Rejection RouteRejection(const traj::LearnOptions& settings, const std::string& mode,
                         const RouteStudy& study) {
  Rejection out;
  out.mode = mode;
  out.generator = study.min_wiggles > 0 ? fmt::format("Poisson, at least {}", study.min_wiggles)
                                        : std::string("Poisson (before)");
  out.seeds = fmt::format("{}..{}", study.first_seed, study.first_seed + study.seeds - 1);
  out.repetitions = study.shapes * study.seeds;
  const auto t0 = std::chrono::steady_clock::now();
  traj::SelectionOptions select = settings.select;
  select.mode = FromName(mode, traj::kSelectionModeNames).value();
  std::vector<char> rejected(static_cast<size_t>(out.repetitions), 0);
  ParallelFor(rejected.size(), [&](size_t i) {
    const auto& clusters =
        study.data[i / static_cast<size_t>(study.seeds)][i % static_cast<size_t>(study.seeds)];
    const uint64_t seed = i % static_cast<size_t>(study.seeds) + study.first_seed;
    traj::FeatureOptions f = settings.features;
    f.vq.random_seed = seed;
    f.hmm.random_seed = seed;
    const std::vector<int> one_cluster(clusters.equalized.size(), 1);
    rejected[i] = Rejected(traj::SelectConsistent(select, f, clusters.equalized, one_cluster),
                           WigglyIndex(clusters));
  });
  for (size_t i = 0; i < rejected.size(); ++i) {
    out.rejected += rejected[i];
    if (study.wiggles[i / static_cast<size_t>(study.seeds)][i % static_cast<size_t>(study.seeds)] >=
        3) {
      ++out.strong_runs;
      out.strong_rejected += rejected[i];
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

constexpr const char* kModes[] = {"thesis", "discrete", "continuous"};

std::string RejectionTable(ThesisReport& report, const std::string& stem,
                           const std::string& caption, const std::vector<Rejection>& rows,
                           const std::string& note, std::string* rates) {
  Table t;
  t.caption = caption;
  const bool strong = !rows.empty() && rows[0].strong_runs > 0;
  const bool by_generator = !rows.empty() && !rows[0].generator.empty();
  t.columns = {"HMM mode", "runs", "rejected", "rejection rate"};
  if (by_generator) t.columns.insert(t.columns.begin() + 1, {"demo 5's wiggles", "data seeds"});
  if (strong) {
    t.columns.insert(t.columns.end(), {"runs, demo 5 with >= 3 wiggles", "rejected", "rate"});
  }
  t.columns.push_back("thesis");
  for (const Rejection& rej : rows) {
    const double rate = static_cast<double>(rej.rejected) / rej.repetitions;
    std::vector<std::string> cells = {rej.mode, std::to_string(rej.repetitions),
                                      std::to_string(rej.rejected), Percent(rate)};
    if (by_generator) cells.insert(cells.begin() + 1, {rej.generator, rej.seeds});
    if (strong) {
      cells.insert(cells.end(),
                   {std::to_string(rej.strong_runs), std::to_string(rej.strong_rejected),
                    Percent(static_cast<double>(rej.strong_rejected) / rej.strong_runs)});
    }
    cells.push_back(rej.mode == "thesis" ? Percent(kThesisExp5RejectionRate, 0) + " of 1000"
                                         : Empty());
    t.AddRow(cells);
    // The page's summary names the rates of the current generator only (the last rows).
    if (by_generator && rej.generator != rows.back().generator) continue;
    *rates += fmt::format("{}{} {}", rates->empty() ? "" : ", ", rej.mode, Percent(rate));
    if (by_generator) *rates += fmt::format(" (seeds {})", rej.seeds);
    if (strong && !by_generator) {
      *rates += fmt::format(" ({} with >= 3 wiggles)",
                            Percent(static_cast<double>(rej.strong_rejected) / rej.strong_runs));
    }
  }
  t.note = note;
  return report.WriteTable(stem, t);
}

void Experiment5(ThesisReport& report, std::string& page) {
  const uint64_t seed = report.options().random_seed;
  const std::string dir = "ch4_learning/";
  // The thesis mode's step; the repetitions below vary the mode and the seeds only.
  traj::LearnOptions options = ExperimentLearn("ch4-exp5", "{out}/thesis");
  options.clustering.random_seed = seed;
  options.ApplySeed();
  const auto demos = synth::Ch4Exp5Demos(seed);
  const traj::LearnResult r = traj::RunLearn(options, demos);
  const std::string link15 =
      PathFigure(report, dir + "figure_4_15", r,
                 "Experiment 5: demonstrations (5 = wiggly) and the NURBS of the selected ones");
  std::string selected;
  for (const auto& c : r.selection.clusters) {
    for (size_t k = 0; k < c.members.size(); ++k) {
      if (c.selected[k]) {
        selected += (selected.empty() ? "" : ", ") + r.clusters.demo_names[c.members[k]];
      }
    }
  }
  report.Record({"figure 4.15", "NURBS and sampled points for experiment 5", true, link15,
                 SyntheticSource("ch4-exp5", seed),
                 fmt::format("{} cluster(s) (thesis: 1); selected demos {}",
                             r.clusters.clustering.num_clusters, selected)});

  const bool quick = report.options().quick;
  const int reps = quick ? 20 : kThesisExp5Repetitions;
  std::vector<Rejection> same_data, routes;
  for (const std::string mode : kModes) {
    same_data.push_back(RepeatSelection(options, mode, r.clusters, seed, reps));
  }
  const int route_shapes = quick ? 3 : 12, route_seeds = quick ? 2 : 25;
  // The plain process of before; the current generator on the seeds studied while fixing the
  // selection (issue 14), on twice as many further seeds (looked at in issue 14 part 3 while
  // choosing the thesis mode's code-word numbering) and on a third set looked at only after.
  const int held_out_seeds = 2 * route_seeds;
  for (const auto& [min_wiggles, first, count] :
       {std::tuple{0, 1, route_seeds}, std::tuple{synth::kCh4Exp5MinWiggles, 1, route_seeds},
        std::tuple{synth::kCh4Exp5MinWiggles, route_seeds + 1, held_out_seeds},
        std::tuple{synth::kCh4Exp5MinWiggles, route_seeds + held_out_seeds + 1, held_out_seeds}}) {
    const RouteStudy study = MakeRouteStudy(options, route_shapes, count, min_wiggles, first);
    for (const std::string mode : kModes) routes.push_back(RouteRejection(options, mode, study));
  }

  std::string rates, route_rates;
  const std::string md = RejectionTable(
      report, dir + "exp5_rejection",
      "Experiment 5: how often the wiggly demonstration is rejected", same_data,
      fmt::format(
          "Ours: {}; {} clusters; each repetition re-runs STFT, k-means (L = 64 per axis) and "
          "Baum-Welch (Q = 10, M = 2) with a different seed on the same demonstrations and "
          "keeps the n = 2 best. Thesis: 94% over 1000 repetitions with the setting of "
          "experiment 4 (its mode is our 'thesis' mode). Before the thesis mode numbered its code "
          "words by the energy outside the window's main lobe (exp5_routes.md says why), it "
          "rejected demo 5 in 89.9% of the repetitions of seed 1.{}",
          SyntheticSource("ch4-exp5", seed), r.clusters.clustering.num_clusters,
          quick ? " Quick mode: reduced repetitions." : ""),
      &rates);
  const std::string routes_md = RejectionTable(
      report, dir + "exp5_routes",
      "Experiment 5 on varied routes: how often the wiggly demonstration is rejected", routes,
      fmt::format(
          "Ours: pbdvr's ch4-exp5 generator on {} route shapes (A, B, C and {} random routes, "
          "synth::Ch4RouteShape) x the data seeds listed; one selection per route and seed "
          "with all five demos in one cluster, k-means and Baum-Welch seeded with the data "
          "seed; thesis parameters (window 20, hop 10, L = 64, Q = 10, M = 2, n = 2). Demo 5's "
          "wiggles (25 mm peak, 3 Hz, transverse) are a Poisson process of 1.5 per second: "
          "before issue 14 plain, so that some runs drew none (nothing to reject) or one; now "
          "conditioned on at least {} (the process redrawn until it has them; the runs that "
          "had enough keep their data). Seeds 1..{} are those the selection was studied on; seeds "
          "{}..{} a second set, looked at when the thesis mode's code-word numbering was chosen "
          "(issue 14 part 3); seeds {}..{} a third set, looked at only after that choice. The "
          "selection code is the same in all rows. The thesis mode numbers each axis's code "
          "words by the energy of their bins outside the main lobe of the Hamming window around "
          "DC (bins >= 3 of 16; bins 1-2 carry 72% and 23% of the DC's amplitude, i.e. the "
          "window's mean position, which the smooth demos' via-point jitter moves as much as "
          "the wiggles do): numbered by the energy of bins >= 1 as before, it rejected demo 5 in "
          "95.0%, 91.5% and 87.2% of the runs of the three sets (12 routes; the discrete and "
          "continuous "
          "modes do not see the numbering). "
          "Baum-Welch re-estimates a mixture component's variance only from two frames' worth "
          "or more (hmm min_variance_occupancy = 2, issue 14): with plain ML a component "
          "holding one frame shrank onto it down to the variance floor, and that frame, "
          "usually one of the wiggly demo's, then scored best of all (before the fix, at least "
          "3 wiggles: thesis mode 91.0% on seeds 1..25 and 88.0% on 26..75, continuous 95.7% "
          "and 98.7%; discrete unchanged). Removing each STFT frame's mean (the DC term and its "
          "leakage through the Hamming window) was tried before that fix and lowers the rates "
          "(thesis mode 87.0% -> 77.0%, continuous 92.3% -> 50.3% with the plain process): a "
          "wiggle shows mostly as a displacement of the window's mean position.{}",
          route_shapes, route_shapes - 3, synth::kCh4Exp5MinWiggles, route_seeds, route_seeds + 1,
          route_seeds + held_out_seeds, route_seeds + held_out_seeds + 1,
          route_seeds + 2 * held_out_seeds, quick ? " Quick mode: reduced counts." : ""),
      &route_rates);
  // Run times vary from run to run: they go to an untracked file, not into the tables.
  std::string timing = "mode,table,runs,seconds\n";
  for (const auto& rej : same_data) {
    timing += fmt::format("{},exp5_rejection,{},{:.2f}\n", rej.mode, rej.repetitions, rej.seconds);
  }
  for (const auto& rej : routes) {
    timing += fmt::format("{},exp5_routes {} seeds {},{},{:.2f}\n", rej.mode, rej.generator,
                          rej.seeds, rej.repetitions, rej.seconds);
  }
  WriteFileAtomic(report.Path(dir + "exp5_timing.csv"), timing);

  report.Record({"ch4-exp5 rejection", "Rejection of the wiggly demonstration per HMM mode", true,
                 md, SyntheticSource("ch4-exp5", seed),
                 rates + " (thesis 94%); varied routes: " + route_rates});
  page += fmt::format(
      "## Experiment 5: robustness of the selection\n\n"
      "Five synthetic demonstrations of 200 samples on one route, the fifth with strong "
      "wiggles ({}). {} cluster(s); selected demos in one run: {}.\n\n"
      "- Figure 4.15: ![paths](figure_4_15.png) (data: figure_4_15_points.csv, "
      "figure_4_15_curves.csv)\n"
      "- [Rejection statistics per HMM mode](exp5_rejection.md): {} over {} repetitions each "
      "(thesis: 94% of 1000).\n"
      "- [The same on varied routes](exp5_routes.md): {} over {} routes (demo 5 with at "
      "least 3 wiggles; the plain Poisson process of before beside it).\n",
      SyntheticSource("ch4-exp5", seed), r.clusters.clustering.num_clusters, selected, rates, reps,
      route_rates, route_shapes);
}

}  // namespace

Chapter Ch4LearningChapter() {
  return {"Chapter 4: trajectory learning (experiments 4 and 5)", [](ThesisReport& report) {
            std::string page =
                "# Chapter 4: trajectory clustering and HMM selection (experiments 4 and 5)\n\n"
                "Algorithm 4 of the thesis run by `pbdvr learn` on synthetic demonstrations "
                "(the thesis's recordings are not available). Every number below computed by "
                "pbdvr is *synthetic*; the thesis's published numbers sit beside them.\n\n";
            Experiment4(report, page);
            Experiment5(report, page);
            report.WritePage("ch4_learning/README.md", page);
          }};
}

}  // namespace pbdvr::report
