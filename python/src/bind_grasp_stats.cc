// Grasp analysis (thesis chapter 5: train, classify with the table 5.1 heuristics, evaluate)
// and the statistics of chapter 6 (descriptive statistics, t intervals, one-way ANOVA, line
// fits, Fitts' law regressions).

#include <fmt/format.h>

#include "common.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/json.h"
#include "pbdvr/grasp/classifier.h"
#include "pbdvr/grasp/evaluation.h"
#include "pbdvr/grasp/postures.h"
#include "pbdvr/guidance/fitts.h"
#include "pbdvr/stats/anova.h"
#include "pbdvr/stats/descriptive.h"
#include "pbdvr/stats/regression.h"

namespace pbdvr::python {
namespace {

using namespace pbdvr::grasp;

py::dict PosturesDict(const PostureSet& set) {
  const size_t n = set.postures.size();
  std::vector<int> trial(n), label(n), contacts(n);
  Eigen::MatrixXd angles(static_cast<Eigen::Index>(n), kNumJoints);
  py::list subject;
  for (size_t i = 0; i < n; ++i) {
    const Posture& p = set.postures[i];
    subject.append(p.subject);
    trial[i] = p.trial;
    label[i] = p.label;
    contacts[i] = p.contacts;
    for (int j = 0; j < kNumJoints; ++j) {
      angles(static_cast<Eigen::Index>(i), j) = p.angles_rad[static_cast<size_t>(j)];
    }
  }
  std::vector<std::string> names;
  // The 22 sensor joints of the angles matrix (the 23rd slot, index abduction of CyberGlove III
  // exports, is not part of this table).
  for (int j = 0; j < kNumJoints; ++j) names.emplace_back(JointNames()[static_cast<size_t>(j)]);
  py::dict d;
  d["subject"] = subject;
  d["trial"] = OutInts(trial);
  d["label"] = OutInts(label);
  d["angles"] = Out(std::move(angles));
  d["contacts"] = OutInts(contacts);
  d["joint_names"] = names;
  return d;
}

GraspModel ModelFrom(const py::object& train, const py::object& options) {
  if (py::isinstance<GraspModel>(train)) return train.cast<GraspModel>();
  const auto o = ResolveOptions<GraspTrainOptions>(options, "grasp");
  RequireValid(o.Check());
  return TrainGraspModel(o, ReadPosturesCsv(py::cast<std::string>(train))).model;
}

py::dict ClassifyBinding(const py::object& train, const std::string& test,
                         const py::object& options, const py::object& train_options) {
  const GraspModel model = ModelFrom(train, train_options);
  const auto o = ResolveOptions<GraspClassifyOptions>(options, "classify");
  RequireValid(o.Check());
  const PostureSet set = ReadPosturesCsv(test);
  GraspClassifyResult r;
  {
    py::gil_scoped_release release;
    r = ClassifyPostures(o, model, set);
  }
  std::vector<int> trial, label, predicted, nearest;
  py::list subject;
  for (size_t i = 0; i < r.predictions.size(); ++i) {
    subject.append(r.predictions[i].subject);
    trial.push_back(r.predictions[i].trial);
    label.push_back(r.predictions[i].label);
    predicted.push_back(r.predictions[i].predicted);
    nearest.push_back(i < r.details.size() ? r.details[i].nearest : 0);
  }
  py::dict d;
  d["subject"] = subject;
  d["trial"] = OutInts(trial);
  d["label"] = OutInts(label);
  d["predicted"] = OutInts(predicted);
  d["nearest"] = OutInts(nearest);
  d["heuristic_changes"] = r.heuristic_changes;
  d["summary"] = r.summary;
  return d;
}

py::dict GraspEvaluateBinding(const py::object& label, const py::object& predicted) {
  const Eigen::MatrixXi l = ToIntMatrix(py::array(label).attr("reshape")(-1, 1), "label");
  const Eigen::MatrixXi p = ToIntMatrix(py::array(predicted).attr("reshape")(-1, 1), "predicted");
  if (l.rows() != p.rows())
    Fail("label and predicted differ in length ({} and {})", l.rows(), p.rows());
  std::vector<Prediction> preds(static_cast<size_t>(l.rows()));
  for (Eigen::Index i = 0; i < l.rows(); ++i) {
    for (int v : {l(i, 0), p(i, 0)}) {
      if (v < 1 || v > kNumGrasps) Fail("row {}: grasp label {} is not in 1..{}", i, v, kNumGrasps);
    }
    preds[static_cast<size_t>(i)].label = l(i, 0);
    preds[static_cast<size_t>(i)].predicted = p(i, 0);
  }
  const ConfusionMatrix c = Confusion(preds);
  Eigen::MatrixXi cm(kNumGrasps, kNumGrasps);
  for (int i = 0; i < kNumGrasps; ++i) {
    for (int j = 0; j < kNumGrasps; ++j) cm(i, j) = c[i][j];
  }
  py::list rates;
  for (const auto& r : Rates(c)) {
    rates.append(py::dict(
        py::arg("name") = r.name, py::arg("trials") = r.trials, py::arg("correct") = r.correct,
        py::arg("rate") = r.trials ? py::object(py::float_(r.rate)) : py::none()));
  }
  py::dict d;
  d["confusion"] = OutInts(cm);
  d["rates"] = rates;
  return d;
}

void BindGrasp(py::module_& m) {
  py::class_<GraspModel>(m, "GraspModel", "Grasp patterns over the selected glove joints.")
      .def_readonly("joints", &GraspModel::joints, "selected joint indices")
      .def_readonly("patterns_kind", &GraspModel::patterns_kind)
      .def_readonly("training_postures", &GraspModel::training_postures)
      .def_property_readonly("pattern_labels",
                             [](const GraspModel& g) {
                               std::vector<int> l;
                               for (const auto& p : g.patterns) l.push_back(p.label);
                               return OutInts(l);
                             })
      .def_property_readonly(
          "patterns",
          [](const GraspModel& g) {
            Eigen::MatrixXd f(static_cast<Eigen::Index>(g.patterns.size()),
                              static_cast<Eigen::Index>(g.joints.size()));
            for (size_t i = 0; i < g.patterns.size(); ++i) {
              for (size_t j = 0; j < g.joints.size(); ++j) {
                f(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
                    g.patterns[i].features_rad[j];
              }
            }
            return Out(std::move(f));
          },
          "(patterns, selected joints), rad")
      .def("to_json", [](const GraspModel& g) { return GraspModelToJson(g).dump(2) + "\n"; })
      .def_static(
          "read",
          [](const std::string& path) { return GraspModelFromJson(ReadJsonFile(path), path); },
          py::arg("path"));
  m.def(
      "read_postures",
      [](const std::string& p, bool labels) { return PosturesDict(ReadPosturesCsv(p, labels)); },
      py::arg("path"), py::arg("require_labels") = true,
      "A grasp postures CSV: subject, trial, label, angles (n, 22; rad), contacts, joint_names.");
  m.def(
      "grasp_train",
      [](const std::string& postures, const py::object& options) {
        const auto o = ResolveOptions<GraspTrainOptions>(options, "grasp");
        RequireValid(o.Check());
        return TrainGraspModel(o, ReadPosturesCsv(postures)).model;
      },
      py::arg("postures"), py::arg("options") = py::none(),
      "`pbdvr grasp train`: a GraspModel from a labelled postures CSV. Options of stage "
      "'grasp_train' ({'grasp.features': 'all'}).");
  AddStage("grasp_train", [] { return DescribeStage<GraspTrainOptions>("grasp"); });
  m.def("grasp_classify", &ClassifyBinding, py::arg("train"), py::arg("test"),
        py::arg("options") = py::none(), py::arg("train_options") = py::none(),
        "`pbdvr grasp classify`: train is a GraspModel or a labelled postures CSV path; test a "
        "postures CSV. Options of stage 'grasp_classify' ({'classify.heuristics': False}). "
        "Returns subject, trial, label, predicted, nearest, heuristic_changes, summary.");
  AddStage("grasp_classify", [] { return DescribeStage<GraspClassifyOptions>("classify"); });
  m.def("grasp_evaluate", &GraspEvaluateBinding, py::arg("label"), py::arg("predicted"),
        "`pbdvr grasp evaluate`: confusion (11 x 11, rows true grasp) and rates (per grasp, "
        "power, precision, overall; rate None without trials), tables 5.2-5.3.");
}

py::dict LineDict(const stats::LineFit& f) {
  py::dict d;
  d["ok"] = f.ok();
  d["message"] = f.message;
  d["n"] = f.n;
  d["slope"] = f.slope;
  d["intercept"] = f.intercept;
  d["r2"] = f.r2;
  d["residual_sd"] = f.residual_sd;
  d["slope_half_width"] = f.slope_half_width;
  d["intercept_half_width"] = f.intercept_half_width;
  d["has_intervals"] = f.has_intervals();
  return d;
}

void BindStats(py::module_& m) {
  m.def(
      "summarize",
      [](const py::object& values) {
        const auto v = ToDoubles(values, "values");
        const stats::Summary s = stats::Summarize(v);
        return py::dict(
            py::arg("n") = s.n,
            py::arg("mean") = s.has_mean() ? py::object(py::float_(s.mean)) : py::none(),
            py::arg("sd") = s.has_sd() ? py::object(py::float_(s.sd)) : py::none());
      },
      py::arg("values"), "n, mean and sample SD (None when undefined).");
  m.def(
      "mean_confidence_interval",
      [](const py::object& values, double level) {
        const auto v = ToDoubles(values, "values");
        const auto ci = stats::MeanConfidenceInterval(v, level);
        return py::dict(py::arg("valid") = ci.valid, py::arg("mean") = ci.mean,
                        py::arg("half_width") = ci.half_width, py::arg("lower") = ci.lower(),
                        py::arg("upper") = ci.upper());
      },
      py::arg("values"), py::arg("level") = 0.95, "Student-t interval of the mean.");
  m.def("student_t_quantile", &stats::StudentTQuantile, py::arg("probability"), py::arg("df"));
  m.def("f_quantile", &stats::FQuantile, py::arg("probability"), py::arg("df1"), py::arg("df2"));
  m.def("f_upper_tail", &stats::FUpperTail, py::arg("f"), py::arg("df1"), py::arg("df2"));
  m.def(
      "anova",
      [](const py::object& groups) {
        std::vector<std::vector<double>> g;
        size_t i = 0;
        for (const py::handle x : groups) g.push_back(ToDoubles(x, fmt::format("groups[{}]", i++)));
        const auto a = stats::OneWayAnova(g);
        py::dict d;
        d["ok"] = a.ok();
        d["message"] = a.message;
        d["num_groups"] = a.num_groups;
        d["num_samples"] = a.num_samples;
        d["ss_between"] = a.ss_between;
        d["ss_within"] = a.ss_within;
        d["df_between"] = a.df_between;
        d["df_within"] = a.df_within;
        d["f"] = a.ok() ? py::object(py::float_(a.f)) : py::none();
        d["p_value"] = a.ok() ? py::object(py::float_(a.p_value)) : py::none();
        return d;
      },
      py::arg("groups"), "One-way ANOVA (fixed effects); f and p_value None when undefined.");
  m.def(
      "fit_line",
      [](const py::object& x, const py::object& y, double level) {
        return LineDict(stats::FitLine(ToDoubles(x, "x"), ToDoubles(y, "y"), level));
      },
      py::arg("x"), py::arg("y"), py::arg("level") = 0.95,
      "Least-squares line y = intercept + slope x with r2 and t-interval half widths.");
  m.def(
      "fitts",
      [](const std::string& path, double max_id) {
        guidance::FittsOptions o;
        o.max_id = max_id;
        RequireValid(o.Check());
        const auto r = guidance::FitFitts(o, guidance::ReadFittsInput(path));
        py::list rows;
        for (const auto& row : r.rows) {
          py::dict d = LineDict(row.fit);
          d["experiment"] = row.experiment;
          d["fixture"] = row.fixture;
          d["measure"] = row.measure;
          d["ids"] = Out(std::vector<double>(row.ids));
          d["times_s"] = Out(std::vector<double>(row.times_s));
          rows.append(d);
        }
        return rows;
      },
      py::arg("path"), py::arg("max_id") = 0.0,
      "`pbdvr fixtures fitts`: Fitts' law T = a + b I_D per experiment, fixture and measure from "
      "a trials or summary CSV (tables 6.8-6.9). One dict per row: slope (b), intercept (a), "
      "r2, n, ids, times_s, ...");
}

}  // namespace

void BindGraspStats(py::module_& m) {
  BindGrasp(m);
  BindStats(m);
}

}  // namespace pbdvr::python
