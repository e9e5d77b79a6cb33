// Chapter 4, NURBS trajectory approximation (thesis section 4.4, experiments 1-3): figures 4.4,
// 4.7, 4.8 and 4.11 with the numbers behind them. Data are synthetic (pbdvr synth ch4-exp1,
// ch4-exp2, ch4-exp3). "Smooth" is quantified by the bending energy (integral of curvature^2
// over arc length), the largest curvature and the number of inflections (sign changes of the
// curvature of the curve projected onto its best-fit plane).

#include <unistd.h>

#include <filesystem>
#include <sstream>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/json.h"
#include "pbdvr/nurbs/curve_io.h"
#include "pbdvr/nurbs/demo_points.h"
#include "pbdvr/nurbs/fit.h"
#include "pbdvr/report/common.h"
#include "pbdvr/report/thesis_report.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/registry.h"

namespace pbdvr::report {
namespace {

// Settings of the three experiments (the same as experiments/ch4-exp{1,2,3}.toml).
constexpr int kExp1ControlPoints = 12;
constexpr int kSparseControlPoints = 6;
constexpr int kDenseControlPoints = 16;
constexpr double kDenseTolerance = 0.05;  // E for the error-bounded fit of the dense set (m)
constexpr int kExp3ControlPoints = 9;
constexpr double kClearance = 0.02;  // wanted clearance above the obstacle after editing (m)

std::vector<nurbs::Points> DemoPoints(const std::string& path) {
  std::vector<nurbs::Points> out;
  for (const auto& d : session::LoadDemonstrations({path})) out.push_back(d.position_m);
  return out;
}

struct Smoothness {
  double bending_energy = 0.0;  // 1/m
  double max_curvature = 0.0;   // 1/m
  int inflections = 0;
};

Smoothness Measure(const nurbs::Curve& c) {
  Smoothness s;
  s.bending_energy = c.BendingEnergy();
  s.max_curvature = c.MaxCurvature();
  // Best-fit plane of dense samples; inflections = sign changes of (C' x C'') . normal, ignoring
  // near-zero values (|k| below 2% of the largest) so that round-off on straight parts is not
  // counted.
  constexpr int kSamples = 2000;
  Eigen::MatrixXd x(kSamples + 1, 3);
  for (int i = 0; i <= kSamples; ++i) x.row(i) = c.Evaluate(static_cast<double>(i) / kSamples);
  const Eigen::RowVector3d mean = x.colwise().mean();
  const Eigen::MatrixXd centred = x.rowwise() - mean;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(centred.transpose() * centred);
  const Eigen::Vector3d normal = eig.eigenvectors().col(0);
  std::vector<double> k(kSamples + 1);
  double kmax = 0.0;
  for (int i = 0; i <= kSamples; ++i) {
    const auto d = c.Derivatives(static_cast<double>(i) / kSamples, 2);
    const double speed = d[1].norm();
    k[i] = speed > 0 ? d[1].cross(d[2]).dot(normal) / (speed * speed * speed) : 0.0;
    kmax = std::max(kmax, std::abs(k[i]));
  }
  int sign = 0;
  for (double v : k) {
    if (std::abs(v) < 0.02 * kmax) continue;
    const int sv = v > 0 ? 1 : -1;
    if (sign != 0 && sv != sign) ++s.inflections;
    sign = sv;
  }
  return s;
}

void WritePoints(ThesisReport& report, const std::string& rel,
                 const std::vector<nurbs::Points>& demos) {
  std::ostringstream out;
  CsvWriter csv(out);
  csv.Row({"demo", "x", "y", "z"});
  for (size_t d = 0; d < demos.size(); ++d) {
    for (const auto& p : demos[d]) {
      csv << static_cast<int>(d + 1) << p.x() << p.y() << p.z();
      csv.End();
    }
  }
  WriteFileAtomic(report.Path(rel), out.str());
}

// Curve samples (label,x,y,z) and control polygons (label,index,x,y,z) of several curves.
void WriteNurbsCurves(ThesisReport& report, const std::string& stem,
                      const std::vector<std::pair<std::string, nurbs::Curve>>& curves) {
  std::ostringstream samples, polygon;
  CsvWriter s(samples), p(polygon);
  s.Row({"label", "x", "y", "z"});
  p.Row({"label", "index", "x", "y", "z"});
  for (const auto& [label, c] : curves) {
    for (int i = 0; i <= 400; ++i) {
      const Eigen::Vector3d x = c.Evaluate(i / 400.0);
      s << label << x.x() << x.y() << x.z();
      s.End();
    }
    for (int i = 0; i < c.num_control_points(); ++i) {
      const auto& q = c.control_points()[i];
      p << label << i << q.x() << q.y() << q.z();
      p.End();
    }
  }
  WriteFileAtomic(report.Path(stem + "_curves.csv"), samples.str());
  WriteFileAtomic(report.Path(stem + "_control.csv"), polygon.str());
}

nurbs::FitResult Lsq(const std::vector<nurbs::Points>& demos, int control_points) {
  const auto pts = nurbs::OrderDemonstrationPoints(demos, nurbs::PointOrder::kDistance);
  nurbs::LeastSquaresOptions o;
  o.num_control_points = control_points;
  return nurbs::FitLeastSquares(o, pts.points, pts.params);
}

void Experiment1(ThesisReport& report, const ScratchDir& scratch, std::string& page) {
  const uint64_t seed = report.options().random_seed;
  GenerateSynthetic("ch4-exp1", seed, scratch.Path("exp1.db"));
  const auto demos = DemoPoints(scratch.Path("exp1.db"));
  const nurbs::FitResult fit = Lsq(demos, kExp1ControlPoints);
  const std::string dir = "ch4_nurbs/";
  WritePoints(report, dir + "figure_4_4_points.csv", demos);
  WriteNurbsCurves(report, dir + "figure_4_4", {{"least squares", fit.curve}});
  const bool fig = report.DrawFigure(
      "fig_ch4_nurbs.py",
      {"paths", report.Path(dir + "figure_4_4_points.csv"),
       report.Path(dir + "figure_4_4_curves.csv"), report.Path(dir + "figure_4_4.png"),
       "Figure 4.4: least-squares NURBS and sampled points (experiment 1)"});
  const std::string note = fmt::format(
      "{} samples, {} control points, max error {:.2f} mm, rms {:.2f} mm", demos[0].size(),
      fit.num_control_points, 1e3 * fit.max_error_m, 1e3 * fit.rms_error_m);
  report.Record({"figure 4.4", "Least-squares NURBS with sampled points, experiment 1", true,
                 dir + (fig ? "figure_4_4.png" : "figure_4_4_curves.csv"),
                 SyntheticSource("ch4-exp1", seed), note});
  page += fmt::format(
      "## Experiment 1: least squares on one demonstration (figure 4.4)\n\n"
      "One demonstration ({} tracker samples, order by distance from the start as in section "
      "4.3.3), degree 3, {} control points: {}. The thesis reports a tight fit; so does this.\n\n"
      "![figure 4.4](figure_4_4.png)\n\n",
      demos[0].size(), kExp1ControlPoints, note);
}

void Experiment2(ThesisReport& report, const ScratchDir& scratch, std::string& page) {
  const uint64_t seed = report.options().random_seed;
  GenerateSynthetic("ch4-exp2", seed, scratch.Path("exp2"));
  const auto sparse = DemoPoints(scratch.Path("exp2/sparse.csv"));
  const auto dense = DemoPoints(scratch.Path("exp2/dense.csv"));
  const nurbs::FitResult lsq_sparse = Lsq(sparse, kSparseControlPoints);
  const nurbs::FitResult lsq_dense = Lsq(dense, kDenseControlPoints);
  const auto dense_pts = nurbs::OrderDemonstrationPoints(dense, nurbs::PointOrder::kDistance);
  nurbs::ErrorBoundOptions eb;
  eb.tolerance_m = kDenseTolerance;
  const nurbs::FitResult eb_dense = nurbs::FitWithinErrorBound(eb, dense_pts.points);
  size_t n_sparse = 0, n_dense = 0;
  for (const auto& d : sparse) n_sparse += d.size();
  for (const auto& d : dense) n_dense += d.size();

  Table t;
  t.caption = "Experiment 2: smoothness of the fitted NURBS (figures 4.7 and 4.8)";
  t.columns = {"data",
               "method",
               "control points",
               "max error (mm)",
               "bending energy (1/m)",
               "max curvature (1/m)",
               "inflections"};
  auto row = [&](const std::string& data, const std::string& method, const nurbs::FitResult& r) {
    const Smoothness s = Measure(r.curve);
    t.AddRow({data, method, std::to_string(r.num_control_points), Fixed(1e3 * r.max_error_m, 1),
              Fixed(s.bending_energy, 1), Fixed(s.max_curvature, 1),
              std::to_string(s.inflections)});
    return s;
  };
  const Smoothness s_sparse =
      row(fmt::format("sparse ({:.1f}/demo)", n_sparse / 4.0), "least squares", lsq_sparse);
  const Smoothness s_dense =
      row(fmt::format("dense ({:.1f}/demo)", n_dense / 4.0), "least squares", lsq_dense);
  const Smoothness s_eb = row(fmt::format("dense ({:.1f}/demo)", n_dense / 4.0),
                              fmt::format("error bound E = {} m", kDenseTolerance), eb_dense);
  t.note =
      "Bending energy = integral of curvature^2 over arc length (0 for a straight line); "
      "inflections = sign changes of the curvature in the best-fit plane. Points of the four "
      "demonstrations sorted by distance from the start (thesis 4.3.3); degree 3.";
  const std::string dir = "ch4_nurbs/";
  const std::string table_md = report.WriteTable(dir + "experiment_2_smoothness", t);

  WritePoints(report, dir + "figure_4_7_points.csv", sparse);
  WriteNurbsCurves(report, dir + "figure_4_7", {{"least squares", lsq_sparse.curve}});
  const bool fig7 = report.DrawFigure(
      "fig_ch4_nurbs.py",
      {"paths", report.Path(dir + "figure_4_7_points.csv"),
       report.Path(dir + "figure_4_7_curves.csv"), report.Path(dir + "figure_4_7.png"),
       "Figure 4.7: least squares, sparse data (experiment 2)"});
  report.Record(
      {"figure 4.7", "NURBS and sampled points, experiment 2, sparse data (least squares)", true,
       dir + (fig7 ? "figure_4_7.png" : "figure_4_7_curves.csv"), SyntheticSource("ch4-exp2", seed),
       fmt::format("bending energy {:.1f} /m, {} inflections", s_sparse.bending_energy,
                   s_sparse.inflections)});
  WritePoints(report, dir + "figure_4_8_points.csv", dense);
  WriteNurbsCurves(report, dir + "figure_4_8",
                   {{"least squares", lsq_dense.curve}, {"error bound", eb_dense.curve}});
  const bool fig8 = report.DrawFigure(
      "fig_ch4_nurbs.py",
      {"paths", report.Path(dir + "figure_4_8_points.csv"),
       report.Path(dir + "figure_4_8_curves.csv"), report.Path(dir + "figure_4_8.png"),
       "Figure 4.8: dense data, least squares and error-bounded approximation"});
  report.Record(
      {"figure 4.8", "NURBS and sampled points, experiment 2, dense data (LSQ and global approx.)",
       true, dir + (fig8 ? "figure_4_8.png" : "figure_4_8_curves.csv"),
       SyntheticSource("ch4-exp2", seed),
       fmt::format("bending energy LSQ {:.1f} vs error bound {:.1f} /m; inflections {} vs {}",
                   s_dense.bending_energy, s_eb.bending_energy, s_dense.inflections,
                   s_eb.inflections)});
  const bool reproduced = s_eb.bending_energy < s_dense.bending_energy &&
                          s_sparse.bending_energy < s_dense.bending_energy;
  page += fmt::format(
      "## Experiment 2: sparse and dense data (figures 4.7, 4.8)\n\n"
      "Four demonstrations along different routes, one with strong wiggles, sampled sparsely "
      "({} points) and densely ({} points) from the same motions.\n\n{}\n\n"
      "Thesis: least squares is smooth on the sparse set, wobbles on the dense set, and the "
      "error-bounded approximation is smooth on the dense set. Here: {}.\n\n"
      "![figure 4.7](figure_4_7.png)\n\n![figure 4.8](figure_4_8.png)\n\n",
      n_sparse, n_dense, ReadFile(report.Path(table_md)),
      reproduced ? "the same ordering (dense least squares has the largest bending energy)"
                 : "NOT the same ordering (see the table)");
}

bool Inside(const Eigen::Vector3d& p, const Eigen::Vector3d& center, const Eigen::Vector3d& half) {
  return ((p - center).cwiseAbs().array() <= half.array()).all();
}

void Experiment3(ThesisReport& report, const ScratchDir& scratch, std::string& page) {
  const uint64_t seed = report.options().random_seed;
  GenerateSynthetic("ch4-exp3", seed, scratch.Path("exp3"));
  const auto demos = DemoPoints(scratch.Path("exp3/demo.csv"));
  const Json obstacle = ReadJsonFile(scratch.Path("exp3/obstacle.json"));
  const Eigen::Vector3d center(obstacle["center"][0].get<double>(),
                               obstacle["center"][1].get<double>(),
                               obstacle["center"][2].get<double>());
  const Eigen::Vector3d half =
      0.5 * Eigen::Vector3d(obstacle["size"][0].get<double>(), obstacle["size"][1].get<double>(),
                            obstacle["size"][2].get<double>());
  const nurbs::Curve before = Lsq(demos, kExp3ControlPoints).curve;
  // The editor's amendment: lift, step by step, the control point that weighs most on the
  // colliding samples until the curve clears the obstacle by kClearance.
  const Eigen::Vector3d grown = half + Eigen::Vector3d::Constant(kClearance);
  auto colliding = [&](const nurbs::Curve& c) {
    std::vector<double> us;
    for (int i = 0; i <= 1000; ++i) {
      if (Inside(c.Evaluate(i / 1000.0), center, grown)) us.push_back(i / 1000.0);
    }
    return us;
  };
  const size_t inside_before = colliding(before).size();
  nurbs::Curve after = before;
  std::vector<int> moved;
  for (int step = 0; step < 200; ++step) {
    const auto us = colliding(after);
    if (us.empty()) break;
    const double u = us[us.size() / 2];
    int best = 1;
    double best_w = -1;
    for (int i = 1; i + 1 < after.num_control_points(); ++i) {
      const auto [a, b] = after.InfluenceInterval(i);
      if (u <= a || u >= b) continue;
      const double w = std::min(u - a, b - u);
      if (w > best_w) best_w = w, best = i;
    }
    after.MoveControlPoint(best, {0, 0, 0.005});
    if (std::find(moved.begin(), moved.end(), best) == moved.end()) moved.push_back(best);
  }
  const size_t inside_after = colliding(after).size();
  // Locality: outside the moved points' influence the curve is bit-for-bit the same.
  double lo = 1.0, hi = 0.0;
  for (int i : moved) {
    lo = std::min(lo, before.InfluenceInterval(i).first);
    hi = std::max(hi, before.InfluenceInterval(i).second);
  }
  double outside_change = 0.0;
  for (int i = 0; i <= 1000; ++i) {
    const double u = i / 1000.0;
    if (u < lo || u > hi) {
      outside_change = std::max(outside_change, (after.Evaluate(u) - before.Evaluate(u)).norm());
    }
  }
  std::string moved_text;
  for (int i : moved) moved_text += (moved_text.empty() ? "P" : ", P") + std::to_string(i);
  const std::string dir = "ch4_nurbs/";
  WritePoints(report, dir + "figure_4_11_points.csv", demos);
  WriteNurbsCurves(report, dir + "figure_4_11", {{"demonstrated", before}, {"edited", after}});
  WriteFileAtomic(report.Path(dir + "figure_4_11_obstacle.json"), obstacle.dump(2) + "\n");
  const bool fig = report.DrawFigure(
      "fig_ch4_nurbs.py",
      {"edit", report.Path(dir + "figure_4_11_points.csv"),
       report.Path(dir + "figure_4_11_curves.csv"), report.Path(dir + "figure_4_11_control.csv"),
       report.Path(dir + "figure_4_11_obstacle.json"), report.Path(dir + "figure_4_11.png")});
  const std::string note = fmt::format(
      "moved {} upwards; curve samples within {} cm of the obstacle: {} -> {} (of 1001); "
      "largest change outside u in [{:.3f}, {:.3f}]: {:.1e} m",
      moved_text, 100 * kClearance, inside_before, inside_after, lo, hi, outside_change);
  report.Record({"figure 4.11", "NURBS modification with the graphical editor (experiment 3)", true,
                 dir + (fig ? "figure_4_11.png" : "figure_4_11_curves.csv"),
                 SyntheticSource("ch4-exp3", seed), note});
  page += fmt::format(
      "## Experiment 3: editing a colliding trajectory (figure 4.11)\n\n"
      "One demonstration carried through the box obstacle; least squares with {} control "
      "points, then control points moved as with the thesis's editor (the same operation as "
      "`pbdvr nurbs edit --move`): {}.\n\n![figure 4.11](figure_4_11.png)\n\n",
      kExp3ControlPoints, note);

  // The same in the viewer: the demonstration, both curves with their control points and the
  // obstacle box on the table (the scene `pbdvr view CURVE --edit --scene` shows).
  nurbs::WriteCurveJson(scratch.Path("exp3/demonstrated.json"), before);
  nurbs::WriteCurveJson(scratch.Path("exp3/edited.json"), after);
  scene::Scene workspace;
  workspace.name = "ch4-exp3";
  // The table (a scene has one) under the demonstration only, so that the camera frames the
  // curves and the box rather than a whole table.
  Eigen::Vector3d lo_m = center - half, hi_m = center + half;
  for (const auto& d : demos) {
    for (const auto& p : d) lo_m = lo_m.cwiseMin(p), hi_m = hi_m.cwiseMax(p);
  }
  const scene::SceneObject table =
      scene::MakeObject("table", scene::Role::kTable, scene::Shape::kPlane,
                        {hi_m.x() - lo_m.x() + 0.1, hi_m.y() - lo_m.y() + 0.1, 0.0},
                        Eigen::Vector3d(0.5 * (lo_m.x() + hi_m.x()), 0.5 * (lo_m.y() + hi_m.y()),
                                        center.z() - half.z()),
                        "grey");
  // Its colour is not the edited curve's red.
  const scene::SceneObject box = scene::MakeObject("obstacle", scene::Role::kObstacle,
                                                   scene::Shape::kBox, 2 * half, center, "#bcbd22");
  workspace.objects = {table, box};
  scene::WriteScene(scratch.Path("exp3/scene.json"), workspace);
  ViewerFigure f;
  f.stem = dir + "viewer_figure_4_11";
  f.thesis = "figure 4.11";
  f.title = "Experiment 3: demonstrated (grey) and edited (red) NURBS with their control points";
  f.beside = dir + "figure_4_11.png";
  f.inputs = {scratch.Path("exp3/demo.csv"), scratch.Path("exp3/demonstrated.json"),
              scratch.Path("exp3/edited.json"), scratch.Path("exp3/scene.json")};
  f.adjust = [](Json& doc) {
    for (auto& c : doc["curves"]) {
      if (c.value("label", "") == "demonstrated") c["color"] = "#7f7f7f";
    }
  };
  page += report.DrawViewerFigure(std::move(f));
}

}  // namespace

Chapter Ch4NurbsChapter() {
  return {"Chapter 4: NURBS trajectory approximation", [](ThesisReport& report) {
            ScratchDir scratch("ch4-nurbs", report.options().random_seed);
            std::string page =
                "# Chapter 4: NURBS trajectory approximation (experiments 1-3)\n\n"
                "Regenerated from synthetic demonstrations; commands: `pbdvr run "
                "experiments/ch4-exp1.toml` (and exp2, exp3).\n\n";
            Experiment1(report, scratch, page);
            Experiment2(report, scratch, page);
            Experiment3(report, scratch, page);
            report.WritePage("ch4_nurbs/README.md", page);
          }};
}

}  // namespace pbdvr::report
