// Trajectory learning (thesis chapter 4): distance matrix, average link (SciPy linkage
// matrix), cut, the clustering stage, HMM selection, the whole of algorithm 4 (`learn`) and
// robot-ready trajectories.

#include <fmt/format.h>

#include "common.h"
#include "pbdvr/traj/learn.h"

namespace pbdvr::python {
namespace {

using namespace pbdvr::traj;
using session::Demonstration;

// Demonstration objects, or (n, 3) arrays (index = position in the list, times at 100 Hz as a
// CSV without t).
std::vector<Demonstration> ToDemos(const py::handle& obj) {
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj) ||
      py::isinstance<py::array>(obj)) {
    Fail("demos: expected a list of pbdvr.Demonstration or of (n, 3) arrays");
  }
  std::vector<Demonstration> out;
  int i = 0;
  for (const py::handle item : obj) {
    if (py::isinstance<Demonstration>(item)) {
      out.push_back(item.cast<Demonstration>());
    } else {
      Demonstration d;
      d.index = i;
      d.position_m = ToPoints(item, fmt::format("demos[{}]", i));
      for (size_t k = 0; k < d.position_m.size(); ++k) d.t_s.push_back(k / 100.0);
      out.push_back(std::move(d));
    }
    ++i;
  }
  return out;
}

std::vector<Path3> ToPaths(const py::handle& obj) {
  std::vector<Path3> paths;
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::array>(obj)) {
    Fail("paths: expected a list of (n, 3) arrays");
  }
  size_t i = 0;
  for (const py::handle item : obj) {
    paths.push_back(py::isinstance<Demonstration>(item)
                        ? item.cast<const Demonstration&>().position_m
                        : ToPoints(item, fmt::format("paths[{}]", i)));
    ++i;
  }
  return paths;
}

py::array LinkageArray(const std::vector<LinkageRow>& rows) {
  Eigen::MatrixXd z(static_cast<Eigen::Index>(rows.size()), 4);
  for (size_t k = 0; k < rows.size(); ++k) {
    z.row(static_cast<Eigen::Index>(k)) << rows[k].left, rows[k].right, rows[k].distance,
        rows[k].size;
  }
  return Out(std::move(z));
}

std::vector<LinkageRow> ToLinkage(const py::handle& obj) {
  const Eigen::MatrixXd z = ToMatrix(obj, "linkage", 4);
  std::vector<LinkageRow> rows;
  const int m = static_cast<int>(z.rows()) + 1;
  for (Eigen::Index k = 0; k < z.rows(); ++k) {
    LinkageRow r;
    r.left = static_cast<int>(z(k, 0));
    r.right = static_cast<int>(z(k, 1));
    r.distance = z(k, 2);
    r.size = static_cast<int>(z(k, 3));
    if (r.left != z(k, 0) || r.right != z(k, 1) || r.left < 0 || r.right < 0 || r.left >= m + k ||
        r.right >= m + k || r.size != z(k, 3)) {
      Fail("linkage: row {}: ids must be whole numbers of earlier clusters (< {})", k, m + k);
    }
    rows.push_back(r);
  }
  return rows;
}

py::dict ClusterDict(ClusterStageResult&& r) {
  py::dict d;
  d["demo_names"] = r.demo_names;
  d["filtered"] = OutList(std::move(r.filtered));
  d["equalized"] = OutList(std::move(r.equalized));
  d["equalized_length"] = r.equalized_length;
  d["distances"] = Out(std::move(r.distances));
  d["labels"] = OutInts(r.clustering.labels);
  d["num_clusters"] = r.clustering.num_clusters;
  d["linkage"] = LinkageArray(r.clustering.linkage);
  d["summary"] = r.summary;
  return d;
}

py::list SelectionList(const SelectionResult& r) {
  py::list out;
  for (const auto& c : r.clusters) {
    py::dict d;
    d["cluster"] = c.cluster;
    d["members"] = OutInts(c.members);
    d["loglik"] = Out(std::vector<double>(c.loglik));
    py::array_t<bool> selected(static_cast<py::ssize_t>(c.selected.size()));
    for (size_t i = 0; i < c.selected.size(); ++i) selected.mutable_at(i) = c.selected[i];
    d["selected"] = selected;
    d["trained"] = c.trained;
    d["convergence"] = Out(std::vector<double>(c.convergence));
    d["iterations"] = c.iterations;
    d["converged"] = c.converged;
    d["message"] = c.message;
    out.append(d);
  }
  return out;
}

// A robot-ready trajectory as a dict of arrays (and its JSON text).
py::dict TrajectoryDict(const RobotTrajectory& t) {
  const size_t n = t.waypoints.size();
  std::vector<double> ts(n), s(n), u(n);
  std::vector<Eigen::Vector3d> p(n), v(n);
  for (size_t i = 0; i < n; ++i) {
    ts[i] = t.waypoints[i].t_s;
    s[i] = t.waypoints[i].s_m;
    u[i] = t.waypoints[i].u;
    p[i] = t.waypoints[i].position_m;
    v[i] = t.waypoints[i].velocity_m_s;
  }
  py::dict d;
  d["t"] = Out(std::move(ts));
  d["s"] = Out(std::move(s));
  d["u"] = Out(std::move(u));
  d["positions"] = Out(std::move(p));
  d["velocities"] = Out(std::move(v));
  d["curve"] = py::cast(t.curve);
  d["frame"] = t.frame;
  d["profile"] = t.profile;
  d["speed_m_s"] = t.speed_m_s;
  d["max_accel_m_s2"] = t.max_accel_m_s2;
  d["length_m"] = t.length_m;
  d["duration_s"] = t.duration_s;
  d["peak_speed_m_s"] = t.peak_speed_m_s;
  d["max_deviation_m"] =
      t.max_deviation_m ? py::object(py::float_(*t.max_deviation_m)) : py::none();
  d["summary"] = t.summary();
  d["json"] = TrajectoryJsonText(t);
  return d;
}

}  // namespace

void BindTraj(py::module_& m) {
  m.def(
      "distance_matrix",
      [](const py::object& paths, const std::string& metric) {
        DistanceOptions o;
        o.metric = ChoiceArg(metric, kDistanceMetricNames, "distance metric must be mean or dtw");
        RequireValid(o.Check());
        const auto p = ToPaths(paths);
        Eigen::MatrixXd d;
        {
          py::gil_scoped_release release;
          d = DistanceMatrix(o, p);
        }
        return Out(std::move(d));
      },
      py::arg("paths"), py::arg("metric") = "mean",
      "The m x m matrix D of thesis 4.3.1 for (n, 3) paths: metric 'mean' (eq. 4.1, equal "
      "lengths) or 'dtw'.");
  m.def(
      "average_link",
      [](const py::object& distances, double threshold_m, int num_clusters) {
        ClusterOptions o;
        o.threshold_m = threshold_m;
        o.num_clusters = num_clusters;
        RequireValid(o.Check());
        const Eigen::MatrixXd d = ToMatrix(distances, "distances");
        ClusterResult r;
        {
          py::gil_scoped_release release;
          r = AverageLinkCluster(o, d);
        }
        py::dict out;
        out["labels"] = OutInts(r.labels);
        out["num_clusters"] = r.num_clusters;
        out["linkage"] = LinkageArray(r.linkage);
        out["summary"] = r.summary;
        return out;
      },
      py::arg("distances"), py::arg("threshold_m") = 0.05, py::arg("num_clusters") = 0,
      "Average-link clustering (eq. 4.2) of a distance matrix. Returns labels (1-based, "
      "numbered by first member), num_clusters and linkage: the SciPy linkage matrix (m - 1, "
      "4) = left, right, distance, size, as scipy.cluster.hierarchy.linkage(method='average').");
  m.def(
      "cut_linkage",
      [](const py::object& linkage, double threshold_m, int num_clusters) {
        const auto rows = ToLinkage(linkage);
        return OutInts(
            CutLinkage(rows, static_cast<int>(rows.size()) + 1, threshold_m, num_clusters));
      },
      py::arg("linkage"), py::arg("threshold_m") = 0.05, py::arg("num_clusters") = 0,
      "Flat clusters (1-based labels) from a linkage matrix: num_clusters remain, or (0) only "
      "merges at distance <= threshold_m.");
  m.def(
      "cluster",
      [](const py::object& demos, const py::object& options) {
        auto o = ResolveOptions<ClusterStageOptions>(options);
        o.ApplySeed();
        RequireValid(o.Check());
        const auto in = ToDemos(demos);
        ClusterStageResult r;
        {
          py::gil_scoped_release release;
          r = RunClusterStage(o, in);
        }
        return ClusterDict(std::move(r));
      },
      py::arg("demos"), py::arg("options") = py::none(),
      "`pbdvr cluster`: distance filter, equalization, distance matrix, average link. Options "
      "of stage 'cluster' (e.g. {'threshold': 0.05} or {'num-clusters': 3}). Returns "
      "demo_names, filtered, equalized, equalized_length, distances, labels, num_clusters, "
      "linkage, summary.");
  AddStage("cluster", [] { return DescribeStage<ClusterStageOptions>(); });
  m.def(
      "select",
      [](const py::object& demos, const py::object& labels, const py::object& options) {
        SelectionOptions s;
        FeatureOptions f;
        OptionRegistry registry;
        s.Describe(registry, "select");
        f.stft.Describe(registry, "stft");
        f.vq.Describe(registry, "vq");
        f.hmm.Describe(registry, "hmm");
        ApplyOptions(registry, options);
        for (const auto& why : {s.Check(), f.stft.Check(), f.vq.Check(), f.hmm.Check()}) {
          RequireValid(why);
        }
        const auto in = ToMatrixList(demos, "demos", 3);
        const Eigen::MatrixXi l = ToIntMatrix(py::array(labels).attr("reshape")(-1, 1), "labels");
        std::vector<int> lab(l.data(), l.data() + l.size());
        SelectionResult r;
        {
          py::gil_scoped_release release;
          r = SelectConsistent(s, f, in, lab);
        }
        py::dict d;
        d["clusters"] = SelectionList(r);
        d["frames_per_demo"] = r.frames_per_demo;
        d["codebook_capped"] = r.codebook_capped;
        d["summary"] = r.summary;
        return d;
      },
      py::arg("demos"), py::arg("labels"), py::arg("options") = py::none(),
      "HMM selection (thesis 4.3.2) of equalized (N, 3) demos with 1-based cluster labels. "
      "Options 'select.*', 'stft.*', 'vq.*', 'hmm.*'. Returns clusters (one dict per cluster: "
      "members best first, loglik, selected, trained, convergence, ...), summary.");
  m.def(
      "learn",
      [](const py::object& demos, const py::object& options) {
        auto o = ResolveOptions<LearnOptions>(options);
        o.ApplySeed();
        RequireValid(o.Check());
        const auto in = ToDemos(demos);
        LearnResult r;
        {
          py::gil_scoped_release release;
          r = RunLearn(o, in);
        }
        py::dict d;
        d["selection"] = SelectionList(r.selection);
        py::list curves, trajectories, fits;
        for (const auto& t : r.trajectories) {
          py::dict f;
          f["cluster"] = t.cluster;
          f["fitted"] = t.fitted;
          f["message"] = t.message;
          f["max_error_m"] = t.fit.max_error_m;
          f["rms_error_m"] = t.fit.rms_error_m;
          fits.append(f);
          curves.append(t.fitted ? py::cast(t.fit.curve) : py::none());
          trajectories.append(t.fitted ? py::object(TrajectoryDict(t.trajectory)) : py::none());
        }
        d["fits"] = fits;
        d["curves"] = curves;
        d["trajectories"] = trajectories;
        d["summary"] = r.summary;
        d["clusters"] = ClusterDict(std::move(r.clusters));
        return d;
      },
      py::arg("demos"), py::arg("options") = py::none(),
      "`pbdvr learn` (thesis algorithm 4) in one call. Options of stage 'learn' (the keys of "
      "experiments/*.toml: {'hmm.states': 10, 'select.num_selected': 2, 'seed': 1}). Returns "
      "clusters (as cluster()), selection (per cluster), fits (per cluster: fitted, message, "
      "max_error_m, rms_error_m), curves (one pbdvr.Curve per cluster, None when not fitted), "
      "trajectories (dicts as trajectory(), None when not fitted) and summary.");
  AddStage("learn", [] { return DescribeStage<LearnOptions>(); });
  m.def(
      "trajectory",
      [](const nurbs::Curve& curve, const py::object& options, const py::object& demo_points,
         const py::object& frame_from_curve) {
        const auto o = ResolveOptions<TrajectoryExportOptions>(options, "trajectory");
        RequireValid(o.Check());
        nurbs::Points pts;
        if (!demo_points.is_none()) pts = ToPoints(demo_points, "demo_points");
        std::optional<Eigen::Isometry3d> frame;
        if (!frame_from_curve.is_none()) frame = ToPose(frame_from_curve, "frame_from_curve");
        RobotTrajectory t;
        {
          py::gil_scoped_release release;
          t = ExportTrajectory(o, curve, pts, frame);
        }
        return TrajectoryDict(t);
      },
      py::arg("curve"), py::arg("options") = py::none(), py::arg("demo_points") = py::none(),
      py::arg("frame_from_curve") = py::none(),
      "`pbdvr trajectory`: waypoints along a curve at a speed with an acceleration limit. "
      "Options 'trajectory.speed', 'trajectory.max_accel', 'trajectory.profile', ... "
      "Returns t, s, u, positions, velocities (arrays), length_m, duration_s, "
      "max_deviation_m, summary and json (the file `pbdvr trajectory` writes).");
  AddStage("trajectory", [] { return DescribeStage<TrajectoryExportOptions>("trajectory"); });
}

}  // namespace pbdvr::python
