// Hidden Markov models (thesis appendix B): Gaussian-mixture and discrete multi-stream models,
// Baum-Welch training, forward scoring, Viterbi, and the JSON model format of `pbdvr hmm`.

#include <fmt/format.h>

#include "common.h"
#include "pbdvr/core/json.h"
#include "pbdvr/hmm/inference.h"
#include "pbdvr/hmm/model_io.h"
#include "pbdvr/hmm/sequences_io.h"
#include "pbdvr/hmm/train.h"

namespace pbdvr::python {
namespace {

using namespace pbdvr::hmm;

Json ParseJson(const std::string& text, const std::string& source) {
  try {
    return Json::parse(text);
  } catch (const std::exception& e) {
    Fail("{}: not valid JSON ({})", source, e.what());
  }
}

// Q x M x D from Q matrices of M x D.
py::array Stack(const std::vector<Eigen::MatrixXd>& per_state) {
  const py::ssize_t q = static_cast<py::ssize_t>(per_state.size());
  const py::ssize_t m = q ? per_state[0].rows() : 0, d = q ? per_state[0].cols() : 0;
  py::array_t<double> a({q, m, d});
  auto w = a.mutable_unchecked<3>();
  for (py::ssize_t i = 0; i < q; ++i) {
    for (py::ssize_t j = 0; j < m; ++j) {
      for (py::ssize_t k = 0; k < d; ++k) w(i, j, k) = per_state[static_cast<size_t>(i)](j, k);
    }
  }
  return a;
}

py::tuple ViterbiTuple(const ViterbiResult& v) {
  return py::make_tuple(OutInts(v.states), v.log_prob);
}

std::vector<Eigen::MatrixXd> Sequences(const py::object& obj, long dim) {
  return ToMatrixList(obj, "sequences", dim);
}

py::dict TrainBinding(const py::object& sequences, const py::object& options,
                      const std::string& emission) {
  const auto o = ResolveOptions<HmmTrainOptions>(options, "hmm");
  RequireValid(o.Check());
  if (emission != "gmm" && emission != "discrete") {
    throw UsageError(fmt::format("emission must be gmm or discrete, got '{}'", emission));
  }
  py::dict d;
  if (emission == "discrete") {
    std::vector<Eigen::MatrixXi> seq;
    size_t i = 0;
    for (const py::handle s : sequences) {
      seq.push_back(ToIntMatrix(s, fmt::format("sequences[{}]", i++)));
    }
    DiscreteTrainResult r;
    {
      py::gil_scoped_release release;
      r = TrainDiscreteHmm(o, seq);
    }
    d["model"] = py::cast(r.model);
    d["loglik_history"] = Out(std::move(r.loglik_history));
    d["iterations"] = r.iterations;
    d["converged"] = r.status == TrainStatus::kConverged;
    d["summary"] = r.summary;
    return d;
  }
  const auto seq = Sequences(sequences, -1);
  GmmTrainResult r;
  {
    py::gil_scoped_release release;
    r = TrainGmmHmm(o, seq);
  }
  d["model"] = py::cast(r.model);
  d["loglik_history"] = Out(std::move(r.loglik_history));
  d["iterations"] = r.iterations;
  d["converged"] = r.status == TrainStatus::kConverged;
  d["summary"] = r.summary;
  return d;
}

void BindGmm(py::module_& m) {
  py::class_<GaussianMixtureHmm>(
      m, "GmmHmm",
      "HMM with Gaussian-mixture emissions, diagonal covariances (thesis eq. 4.5-4.6).")
      .def_readonly("num_states", &GaussianMixtureHmm::num_states)
      .def_readonly("num_mixtures", &GaussianMixtureHmm::num_mixtures)
      .def_readonly("dim", &GaussianMixtureHmm::dim)
      .def_property_readonly(
          "prior", [](const GaussianMixtureHmm& h) { return Out(Eigen::VectorXd(h.prior)); })
      .def_property_readonly(
          "transmat", [](const GaussianMixtureHmm& h) { return Out(Eigen::MatrixXd(h.transmat)); })
      .def_property_readonly(
          "weights", [](const GaussianMixtureHmm& h) { return Out(Eigen::MatrixXd(h.weights)); })
      .def_property_readonly(
          "means", [](const GaussianMixtureHmm& h) { return Stack(h.means); }, "(Q, M, D)")
      .def_property_readonly(
          "variances", [](const GaussianMixtureHmm& h) { return Stack(h.variances); }, "(Q, M, D)")
      .def(
          "score",
          [](const GaussianMixtureHmm& h, const py::object& obs) {
            const Eigen::MatrixXd o = ToMatrix(obs, "obs", h.dim);
            py::gil_scoped_release release;
            return LogLikelihood(h, o);
          },
          py::arg("obs"), "log P(O | lambda) by the scaled forward pass (-inf if impossible)")
      .def(
          "viterbi",
          [](const GaussianMixtureHmm& h, const py::object& obs) {
            const Eigen::MatrixXd o = ToMatrix(obs, "obs", h.dim);
            return ViterbiTuple(Viterbi(h, o));
          },
          py::arg("obs"), "(states, log P(O, path)) of the most likely state path")
      .def(
          "log_emissions",
          [](const GaussianMixtureHmm& h, const py::object& obs) {
            return Out(h.LogEmissions(ToMatrix(obs, "obs", h.dim)));
          },
          py::arg("obs"), "log b_j(o_t): (T, Q)")
      .def("validate", &GaussianMixtureHmm::Validate, "'' when valid, else the reason")
      .def(
          "to_json", [](const GaussianMixtureHmm& h) { return GmmHmmToJson(h).dump(2) + "\n"; },
          "the interchange JSON text `pbdvr hmm train` writes")
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& source) {
            return GmmHmmFromJson(ParseJson(text, source), source);
          },
          py::arg("text"), py::arg("source") = "json")
      .def_static("read", &ReadGmmHmm, py::arg("path"))
      .def(
          "write", [](const GaussianMixtureHmm& h, const std::string& p) { WriteGmmHmm(p, h); },
          py::arg("path"), "writes the JSON file atomically")
      .def("__repr__", [](const GaussianMixtureHmm& h) {
        return fmt::format("<pbdvr.GmmHmm Q={} M={} D={}>", h.num_states, h.num_mixtures, h.dim);
      });
}

void BindDiscrete(py::module_& m) {
  py::class_<DiscreteHmm>(m, "DiscreteHmm",
                          "HMM with S independent categorical streams (one per axis).")
      .def_readonly("num_states", &DiscreteHmm::num_states)
      .def_readonly("num_symbols", &DiscreteHmm::num_symbols)
      .def_property_readonly("num_streams", &DiscreteHmm::num_streams)
      .def_property_readonly("prior",
                             [](const DiscreteHmm& h) { return Out(Eigen::VectorXd(h.prior)); })
      .def_property_readonly("transmat",
                             [](const DiscreteHmm& h) { return Out(Eigen::MatrixXd(h.transmat)); })
      .def_property_readonly(
          "emissions",
          [](const DiscreteHmm& h) {
            py::list out;
            for (const auto& e : h.emissions) out.append(Out(Eigen::MatrixXd(e)));
            return out;
          },
          "per stream: (Q, L_s)")
      .def(
          "score",
          [](const DiscreteHmm& h, const py::object& obs) {
            const Eigen::MatrixXi o = ToIntMatrix(obs, "obs", h.num_streams());
            py::gil_scoped_release release;
            return LogLikelihood(h, o);
          },
          py::arg("obs"), "log P(O | lambda) (-inf if impossible)")
      .def(
          "viterbi",
          [](const DiscreteHmm& h, const py::object& obs) {
            return ViterbiTuple(Viterbi(h, ToIntMatrix(obs, "obs", h.num_streams())));
          },
          py::arg("obs"), "(states, log P(O, path))")
      .def("validate", &DiscreteHmm::Validate)
      .def("to_json", [](const DiscreteHmm& h) { return DiscreteHmmToJson(h).dump(2) + "\n"; })
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& source) {
            return DiscreteHmmFromJson(ParseJson(text, source), source);
          },
          py::arg("text"), py::arg("source") = "json")
      .def_static("read", &ReadDiscreteHmm, py::arg("path"))
      .def(
          "write", [](const DiscreteHmm& h, const std::string& p) { WriteDiscreteHmm(p, h); },
          py::arg("path"))
      .def("__repr__", [](const DiscreteHmm& h) {
        return fmt::format("<pbdvr.DiscreteHmm Q={} streams={}>", h.num_states, h.num_streams());
      });
}

}  // namespace

void BindHmm(py::module_& m) {
  BindGmm(m);
  BindDiscrete(m);
  m.def("hmm_train", &TrainBinding, py::arg("sequences"), py::arg("options") = py::none(),
        py::arg("emission") = "gmm",
        "`pbdvr hmm train`: Baum-Welch on a list of (T_k, dim) sequences (segmental k-means "
        "start). Options of stage 'hmm' ({'hmm.states': 10, 'hmm.mixtures': 2, ...}); "
        "emission 'gmm' or 'discrete' (integer symbols). Returns model, loglik_history, "
        "iterations, converged, summary.");
  AddStage("hmm", [] { return DescribeStage<HmmTrainOptions>("hmm"); });
  m.def(
      "hmm_read",
      [](const std::string& path) -> py::object {
        const Json j = ReadJsonFile(path);
        if (IsDiscreteHmmJson(j)) return py::cast(DiscreteHmmFromJson(j, path));
        return py::cast(GmmHmmFromJson(j, path));
      },
      py::arg("path"), "A model JSON file of either kind (GmmHmm or DiscreteHmm).");
  m.def(
      "read_sequences_csv",
      [](const std::string& path) {
        SequenceSet s = ReadSequencesCsv(path);
        py::list seqs;
        for (auto& x : s.sequences) seqs.append(Out(std::move(x)));
        py::dict d;
        d["ids"] = s.ids;
        d["sequences"] = seqs;
        d["columns"] = s.columns;
        return d;
      },
      py::arg("path"),
      "A sequences CSV (seq,o1,o2,...): ids, sequences (list of arrays), columns.");
}

}  // namespace pbdvr::python
