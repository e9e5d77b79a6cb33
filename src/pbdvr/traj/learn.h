#pragma once
// The trajectory-learning pipeline (thesis algorithm 4): demonstrations -> distance filter ->
// equalization -> distance matrix (eq. 4.1) -> average-link clustering (eq. 4.2) -> STFT +
// k-means symbols -> one HMM per cluster, scoring and selection of the n best -> one NURBS per
// cluster fitted to the selected demonstrations -> one robot-ready trajectory per cluster.
//
// Seeds: `learn.random_seed` (the `--seed` flag) is copied into every stage's random_seed
// (equalization, k-means, HMM initialisation) so one number reproduces a run; each stage derives
// its own streams from it. Set it to 0 to use the per-stage seeds as given.
//
// Degenerate inputs (documented results, never a crash or a NaN): one demonstration gives one
// cluster whose selection is skipped (fewer than n) and whose NURBS fits that demonstration;
// identical demonstrations give one cluster with all distances 0 and equal scores (the first n
// in input order are selected). Errors (pbdvr::Error naming the demonstration): no
// demonstration, a demonstration with fewer than 2 samples, fewer STFT frames than HMM states.

#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/hmm/train.h"
#include "pbdvr/nurbs/demo_points.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/signal/distance_filter.h"
#include "pbdvr/signal/equalize.h"
#include "pbdvr/traj/cluster.h"
#include "pbdvr/traj/distance.h"
#include "pbdvr/traj/selection.h"
#include "pbdvr/traj/trajectory_export.h"

namespace pbdvr {
class AtomicDir;
class OptionRegistry;
}  // namespace pbdvr

namespace pbdvr::traj {

// lsq (least squares, eq. 4.9) | errbound (error-bounded): the names of `learn`'s --fit.method,
// the same as `pbdvr nurbs fit --method` (nurbs::DemoFitMethod). The bound fit's own options
// keep their section [bound] (an unknown section of a config file is not an error, so renaming
// it would silently drop a user's [bound] tolerance).
enum class FitMethod { kLeastSquares, kErrorBound };
inline constexpr EnumName<FitMethod> kFitMethodNames[] = {{FitMethod::kLeastSquares, "lsq"},
                                                          {FitMethod::kErrorBound, "errbound"}};
// The method's option name ("lsq", "errbound"); empty for a value outside the enum.
inline std::string_view ToString(FitMethod m) { return NameOf(m, kFitMethodNames); }

struct FitStageOptions {
  // Least squares (default) or error-bounded. The bound fit interpolates the union of several
  // selected demos and can overshoot between samples; least squares with a fixed number of
  // control points averages them into one smooth path.
  FitMethod method = FitMethod::kLeastSquares;
  // arclength (default: each point at its normalized arc length within its own demo) |
  // distance (the thesis: all points sorted by distance to Q0, which zig-zags between two
  // selected demos of one route and fails on paths that come back).
  nurbs::PointOrder order = nurbs::PointOrder::kArcLength;
  nurbs::LeastSquaresOptions lsq = [] {
    nurbs::LeastSquaresOptions o;
    o.num_control_points = 12;  // enough for a route around two obstacles, few enough to be smooth
    return o;
  }();
  nurbs::ErrorBoundOptions bound;
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

// Options of clustering alone (`pbdvr cluster`).
struct ClusterStageOptions {
  signal::DistanceFilterOptions filter;
  signal::EqualizeOptions equalize;
  DistanceOptions distance;
  ClusterOptions cluster;
  uint64_t random_seed = 1;  // copied into equalize.random_seed unless 0
  std::string Check() const;
  // Sections filter, equalize, distance, cluster, learn (random_seed); aliases --threshold,
  // --num-clusters, --equalize, --seed.
  void Describe(OptionRegistry& registry);
  void ApplySeed();
};

struct LearnOptions {
  ClusterStageOptions clustering;
  FeatureOptions features;             // sections stft, vq, hmm
  SelectionOptions select;             // section select
  FitStageOptions fit;                 // sections fit, lsq, bound
  TrajectoryExportOptions trajectory;  // section export
  bool fit_trajectories = true;        // false: stop after selection (fit.enabled)
  std::string Check() const;
  void Describe(OptionRegistry& registry);
  void ApplySeed();  // copies clustering.random_seed into every stage seed (unless 0)
};

struct ClusterStageResult {
  std::vector<std::string> demo_names;  // the `demo` ids (file:id when ids repeat)
  // Manifest columns (subject, condition, ...; session/inputs.h) of each demo, as extra columns
  // of clusters.csv and selection.csv: label_names in first-seen order, demo_labels[i] the
  // values of demo i over them.
  std::vector<std::string> label_names;
  std::vector<std::vector<std::string>> demo_labels;
  std::vector<Eigen::MatrixXd> filtered;   // after the distance filter, n_i x 3
  std::vector<Eigen::MatrixXd> equalized;  // N x 3 each
  int equalized_length = 0;                // N
  Eigen::MatrixXd distances;               // m x m
  ClusterResult clustering;
  std::string summary;
};

struct ClusterTrajectory {
  int cluster = 0;
  bool fitted = false;
  std::string message;  // why not fitted, or the fit summary
  nurbs::FitResult fit;
  RobotTrajectory trajectory;
};

struct LearnResult {
  ClusterStageResult clusters;
  SelectionResult selection;
  std::vector<ClusterTrajectory> trajectories;  // one per cluster when fit_trajectories
  std::string summary;
};

// Throws pbdvr::Error on bad input (see the top of this file).
ClusterStageResult RunClusterStage(const ClusterStageOptions& options,
                                   const std::vector<session::Demonstration>& demos);
LearnResult RunLearn(const LearnOptions& options, const std::vector<session::Demonstration>& demos);

// Output files. clusters.csv `demo,cluster`; linkage.csv `left,right,distance,size`;
// selection.csv `cluster,demo,loglik,selected` (loglik empty when the cluster was not
// trained); clusters.csv and selection.csv end with the label columns, if any; convergence.csv
// `cluster,iteration,loglik`; trajectory_<cluster>.json/.csv.
void WriteClustersCsv(std::ostream& out, const ClusterStageResult& result);
void WriteLinkageCsv(std::ostream& out, const ClusterResult& clustering);
// Writes every file above into `dir` (not committed) and summary.json.
void WriteLearnOutputs(const AtomicDir& dir, const LearnResult& result);

}  // namespace pbdvr::traj
