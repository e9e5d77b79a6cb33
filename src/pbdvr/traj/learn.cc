#include "pbdvr/traj/learn.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/options.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/nurbs/demo_points.h"
#include "pbdvr/traj/trajectory_export.h"
#include "pbdvr/version.h"

namespace pbdvr::traj {
namespace {

void AliasOnce(OptionRegistry& registry, const std::string& key, const std::string& alias) {
  for (const auto& f : registry.fields()) {
    if (f.key == alias) return;
    for (const auto& a : f.aliases) {
      if (a == alias) return;
    }
  }
  registry.Alias(key, alias);
}

std::string FirstProblem(std::initializer_list<std::string> problems) {
  for (const auto& p : problems) {
    if (!p.empty()) return p;
  }
  return {};
}

std::vector<std::string> DemoNames(const std::vector<session::Demonstration>& demos) {
  std::set<int> ids;
  for (const auto& d : demos) ids.insert(d.index);
  const bool unique = ids.size() == demos.size();
  std::vector<std::string> names;
  for (const auto& d : demos) {
    names.push_back(
        unique ? std::to_string(d.index)
               : fmt::format("{}:{}", std::filesystem::path(d.source).stem().string(), d.index));
  }
  // Files of one name in different folders (subject1/take.db, subject2/take.db): their paths.
  if (std::set<std::string>(names.begin(), names.end()).size() != names.size()) {
    for (size_t i = 0; i < demos.size(); ++i) {
      names[i] =
          fmt::format("{}:{}", std::filesystem::path(demos[i].source).replace_extension().string(),
                      demos[i].index);
    }
  }
  return names;
}

void AddLabels(const std::vector<session::Demonstration>& demos, ClusterStageResult& r) {
  for (const auto& d : demos) {
    for (const auto& [name, value] : d.labels) {
      if (std::find(r.label_names.begin(), r.label_names.end(), name) == r.label_names.end()) {
        r.label_names.push_back(name);
      }
    }
  }
  for (const auto& d : demos) {
    std::vector<std::string> row;
    for (const auto& name : r.label_names) row.push_back(session::InputList::Label(d.labels, name));
    r.demo_labels.push_back(std::move(row));
  }
}

}  // namespace

std::string FitStageOptions::Check() const {
  if (ToString(method).empty()) return "fit method must be lsq or errbound";
  if (ToString(order).empty()) return "fit order must be distance or arclength";
  return method == FitMethod::kLeastSquares ? lsq.Check() : bound.Check();
}

void FitStageOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.AddEnum(section, "method", &method, kFitMethodNames,
                   "NURBS fit: least squares (eq. 4.9) or global approximation within a bound");
  registry.AddEnum(section, "order", &order, nurbs::kPointOrderNames,
                   "order of the selected points: by distance to the start (thesis) or arc "
                   "length");
  lsq.Describe(registry, "lsq");
  bound.Describe(registry, "bound");
  registry.RenamedValue(std::string(section) + ".method", "bound", "errbound");
}

std::string ClusterStageOptions::Check() const {
  return FirstProblem({filter.Check(), equalize.Check(), distance.Check(), cluster.Check()});
}

void ClusterStageOptions::Describe(OptionRegistry& registry) {
  filter.Describe(registry, "filter");
  equalize.Describe(registry, "equalize");
  distance.Describe(registry, "distance");
  cluster.Describe(registry, "cluster");
  registry.Add("learn", "random_seed", &random_seed,
               "seed copied into every stage's random_seed (0: use the per-stage seeds)");
  AliasOnce(registry, "equalize.method", "equalize");
  AliasOnce(registry, "learn.random_seed", "seed");
  registry.Renamed("learn", "seed", "random_seed");
}

void ClusterStageOptions::ApplySeed() {
  if (random_seed != 0) equalize.random_seed = random_seed;
}

std::string LearnOptions::Check() const {
  return FirstProblem({clustering.Check(), features.stft.Check(), features.vq.Check(),
                       features.hmm.Check(), select.Check(),
                       fit_trajectories ? fit.Check() : std::string(),
                       fit_trajectories ? trajectory.Check() : std::string()});
}

void LearnOptions::Describe(OptionRegistry& registry) {
  clustering.Describe(registry);
  features.stft.Describe(registry, "stft");
  features.vq.Describe(registry, "vq");
  features.hmm.Describe(registry, "hmm");
  select.Describe(registry, "select");
  registry.Add("fit", "enabled", &fit_trajectories,
               "fit one NURBS and write one robot-ready trajectory per cluster");
  fit.Describe(registry, "fit");
  trajectory.Describe(registry, "export");
}

void LearnOptions::ApplySeed() {
  clustering.ApplySeed();
  if (clustering.random_seed != 0) {
    features.vq.random_seed = clustering.random_seed;
    features.hmm.random_seed = clustering.random_seed;
  }
}

ClusterStageResult RunClusterStage(const ClusterStageOptions& options,
                                   const std::vector<session::Demonstration>& demos) {
  if (const std::string p = options.Check(); !p.empty()) Fail("{}", p);
  if (demos.empty()) Fail("no demonstrations");
  ClusterStageResult r;
  r.demo_names = DemoNames(demos);
  AddLabels(demos, r);
  // One demonstration per item, each into its own slot; the error of the lowest failing index
  // is the one reported, as in a serial loop.
  r.filtered.resize(demos.size());
  ParallelFor(demos.size(), [&](size_t i) {
    const auto& d = demos[i];
    if (d.position_m.size() < 2) {
      Fail("{}: demonstration {} has {} sample(s); at least 2 are needed", d.source,
           r.demo_names[i], d.position_m.size());
    }
    Eigen::MatrixXd m(static_cast<Eigen::Index>(d.position_m.size()), 3);
    for (size_t k = 0; k < d.position_m.size(); ++k) {
      if (!d.position_m[k].allFinite()) {
        Fail("{}: demonstration {} sample {}: position is not finite", d.source, r.demo_names[i],
             k);
      }
      m.row(static_cast<Eigen::Index>(k)) = d.position_m[k].transpose();
    }
    Eigen::MatrixXd f = signal::DistanceFilter(options.filter, m);
    if (f.rows() < 2) {
      Fail("{}: demonstration {} keeps {} sample(s) after the distance filter (min {} m)", d.source,
           r.demo_names[i], f.rows(), options.filter.min_distance_m);
    }
    r.filtered[i] = std::move(f);
  });
  signal::EqualizeResult eq = signal::Equalize(options.equalize, r.filtered);
  r.equalized = std::move(eq.demos);
  r.equalized_length = eq.length;
  // DTW compares the filtered demonstrations as recorded; eq. 4.1 needs the equalized ones.
  const auto& for_distance =
      options.distance.metric == DistanceMetric::kDtw ? r.filtered : r.equalized;
  std::vector<Path3> paths(for_distance.size());
  ParallelFor(for_distance.size(), [&](size_t i) {
    const Eigen::MatrixXd& m = for_distance[i];
    paths[i].reserve(static_cast<size_t>(m.rows()));
    for (Eigen::Index k = 0; k < m.rows(); ++k) paths[i].emplace_back(m.row(k).transpose());
  });
  r.distances = DistanceMatrix(options.distance, paths);
  r.clustering = AverageLinkCluster(options.cluster, r.distances);
  r.summary = fmt::format("{} (equalized to {} samples by {}, {} distance)", r.clustering.summary,
                          r.equalized_length, ToString(options.equalize.method),
                          ToString(options.distance.metric));
  return r;
}

namespace {

ClusterTrajectory FitCluster(const LearnOptions& options, const ClusterStageResult& clusters,
                             const ClusterSelection& sel) {
  ClusterTrajectory out;
  out.cluster = sel.cluster;
  std::vector<nurbs::Points> demos;
  nurbs::Points all;
  for (size_t k = 0; k < sel.members.size(); ++k) {
    if (!sel.selected[k]) continue;
    const Eigen::MatrixXd& m = clusters.filtered[sel.members[k]];
    nurbs::Points p;
    for (Eigen::Index r = 0; r < m.rows(); ++r) p.emplace_back(m.row(r).transpose());
    all.insert(all.end(), p.begin(), p.end());
    demos.push_back(std::move(p));
  }
  try {
    const nurbs::OrderedPoints ordered = nurbs::OrderDemonstrationPoints(demos, options.fit.order);
    if (options.fit.method == FitMethod::kLeastSquares) {
      nurbs::LeastSquaresOptions lsq = options.fit.lsq;
      lsq.num_control_points =
          std::min(lsq.num_control_points, static_cast<int>(ordered.points.size()));
      lsq.degree = std::min(lsq.degree, lsq.num_control_points - 1);
      out.fit = nurbs::FitLeastSquares(lsq, ordered.points, ordered.params);
    } else {
      out.fit = nurbs::FitWithinErrorBound(options.fit.bound, ordered.points, ordered.params);
    }
    out.trajectory = ExportTrajectory(options.trajectory, out.fit.curve, all);
  } catch (const Error& e) {
    Fail("cluster {}: NURBS fit of the {} selected demonstration(s): {}", sel.cluster, demos.size(),
         e.what());
  }
  out.fitted = true;
  out.message = out.fit.summary();
  return out;
}

}  // namespace

LearnResult RunLearn(const LearnOptions& options,
                     const std::vector<session::Demonstration>& demos) {
  if (const std::string p = options.Check(); !p.empty()) Fail("{}", p);
  LearnResult r;
  Progress progress("learn", 3);
  progress.Set(0, "clustering");
  r.clusters = RunClusterStage(options.clustering, demos);
  progress.Set(1, "HMM selection");
  r.selection = SelectConsistent(
      options.select, options.features, r.clusters.equalized, r.clusters.clustering.labels,
      [&](size_t done, size_t total) {
        progress.Set(1, fmt::format("HMM selection, {} of {} clusters", done, total));
      });
  progress.Set(2, "NURBS fit");
  if (options.fit_trajectories) {
    // One independent fit per cluster, each into its own slot (the first failing cluster's
    // error is the one reported, as in a serial loop).
    r.trajectories.resize(r.selection.clusters.size());
    ParallelFor(r.selection.clusters.size(), [&](size_t c) {
      r.trajectories[c] = FitCluster(options, r.clusters, r.selection.clusters[c]);
    });
  }
  progress.Set(3);
  int selected = 0;
  for (const auto& c : r.selection.clusters) {
    selected += static_cast<int>(std::count(c.selected.begin(), c.selected.end(), true));
  }
  r.summary =
      fmt::format("{} demonstrations, {} clusters, {} selected ({} mode), {}", demos.size(),
                  r.clusters.clustering.num_clusters, selected, ToString(options.select.mode),
                  options.fit_trajectories ? fmt::format("{} trajectories", r.trajectories.size())
                                           : std::string("no NURBS fit (fit.enabled = false)"));
  return r;
}

void WriteClustersCsv(std::ostream& out, const ClusterStageResult& result) {
  CsvWriter csv(out);
  std::vector<std::string> header = {"demo", "cluster"};
  header.insert(header.end(), result.label_names.begin(), result.label_names.end());
  csv.Row(header);
  for (size_t i = 0; i < result.demo_names.size(); ++i) {
    csv << result.demo_names[i] << result.clustering.labels[i];
    for (const auto& v : result.demo_labels[i]) csv << v;
    csv.End();
  }
}

void WriteLinkageCsv(std::ostream& out, const ClusterResult& clustering) {
  CsvWriter csv(out);
  csv.Row({"left", "right", "distance", "size"});
  for (const auto& row : clustering.linkage) {
    csv << row.left << row.right << row.distance << row.size;
    csv.End();
  }
}

namespace {

void WriteSelectionCsv(std::ostream& out, const LearnResult& result) {
  const auto& names = result.clusters.demo_names;
  CsvWriter csv(out);
  std::vector<std::string> header = {"cluster", "demo", "loglik", "selected"};
  const auto& label_names = result.clusters.label_names;
  header.insert(header.end(), label_names.begin(), label_names.end());
  csv.Row(header);
  for (const auto& c : result.selection.clusters) {
    for (size_t k = 0; k < c.members.size(); ++k) {
      csv << c.cluster << names[c.members[k]];
      if (c.trained && std::isfinite(c.loglik[k])) {
        csv << c.loglik[k];
      } else {
        csv << std::string_view();
      }
      csv << (c.selected[k] ? 1 : 0);
      for (const auto& v : result.clusters.demo_labels[c.members[k]]) csv << v;
      csv.End();
    }
  }
}

void WriteConvergenceCsv(std::ostream& out, const LearnResult& result) {
  CsvWriter csv(out);
  csv.Row({"cluster", "iteration", "loglik"});
  for (const auto& c : result.selection.clusters) {
    for (size_t k = 0; k < c.convergence.size(); ++k) {
      if (!std::isfinite(c.convergence[k])) continue;
      csv << c.cluster << k << c.convergence[k];
      csv.End();
    }
  }
}

Json SummaryJson(const LearnResult& result) {
  const auto& names = result.clusters.demo_names;
  Json clusters = Json::array();
  for (const auto& c : result.selection.clusters) {
    Json j;
    j["cluster"] = c.cluster;
    j["size"] = c.members.size();
    Json members = Json::array(), selected = Json::array();
    for (size_t k = 0; k < c.members.size(); ++k) {
      members.push_back(names[c.members[k]]);
      if (c.selected[k]) selected.push_back(names[c.members[k]]);
    }
    j["members"] = members;
    j["selected"] = selected;
    j["trained"] = c.trained;
    j["iterations"] = c.iterations;
    j["converged"] = c.converged;
    j["message"] = c.message;
    for (const auto& t : result.trajectories) {
      if (t.cluster != c.cluster || !t.fitted) continue;
      j["trajectory"] = fmt::format("trajectory_{}.json", c.cluster);
      j["control_points"] = t.fit.num_control_points;
      j["fit_max_error_m"] = t.fit.max_error_m;
      j["length_m"] = t.trajectory.length_m;
      j["duration_s"] = t.trajectory.duration_s;
    }
    clusters.push_back(j);
  }
  Json summary;
  summary["version"] = std::string(kVersion);
  summary["num_demos"] = names.size();
  summary["equalized_length"] = result.clusters.equalized_length;
  summary["num_clusters"] = result.clusters.clustering.num_clusters;
  summary["frames_per_demo"] = result.selection.frames_per_demo;
  summary["codebook_capped"] = result.selection.codebook_capped;
  summary["clusters"] = clusters;
  summary["trajectories_written"] = result.trajectories.size();
  summary["summary"] = result.summary;
  return summary;
}

}  // namespace

void WriteLearnOutputs(const AtomicDir& dir, const LearnResult& result) {
  // Each file is an item of one loop over the cores: the trajectories' JSON and CSV (100-200 kB
  // each) first, so that the small files fill in around them (as one item per trajectory, 3
  // trajectories on 2 cores took the time of 2).
  struct Output {
    std::string name;
    std::function<void(std::ostream&)> write;
  };
  std::vector<Output> outputs;
  for (const ClusterTrajectory& t : result.trajectories) {
    if (!t.fitted) continue;
    const std::string stem = fmt::format("trajectory_{}", t.cluster);
    outputs.push_back(
        {stem + ".json", [&t](auto& out) { WriteTrajectoryJson(out, t.trajectory); }});
    outputs.push_back({stem + ".csv", [&t](auto& out) { WriteTrajectoryCsv(out, t.trajectory); }});
  }
  outputs.push_back({"clusters.csv", [&](auto& out) { WriteClustersCsv(out, result.clusters); }});
  outputs.push_back(
      {"linkage.csv", [&](auto& out) { WriteLinkageCsv(out, result.clusters.clustering); }});
  outputs.push_back({"selection.csv", [&](auto& out) { WriteSelectionCsv(out, result); }});
  outputs.push_back({"convergence.csv", [&](auto& out) { WriteConvergenceCsv(out, result); }});
  outputs.push_back(
      {"summary.json", [&](auto& out) { out << SummaryJson(result).dump(2) << "\n"; }});
  ParallelFor(outputs.size(), [&](size_t k) {
    AtomicFile file(dir.Path(outputs[k].name));
    outputs[k].write(file.stream());
    file.Commit();
  });
}

}  // namespace pbdvr::traj
