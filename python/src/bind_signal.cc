// Signal stages of thesis 4.3: distance filter, equalization, STFT, k-means vector quantization
// and the per-axis spectral symbols of algorithm 4.

#include "common.h"
#include "pbdvr/signal/distance_filter.h"
#include "pbdvr/signal/equalize.h"
#include "pbdvr/signal/spectral_symbols.h"
#include "pbdvr/signal/stft.h"
#include "pbdvr/signal/vq.h"

namespace pbdvr::python {
namespace {

using namespace pbdvr::signal;

py::dict EqualizeBinding(const py::object& demos, const py::object& options) {
  const auto o = ResolveOptions<EqualizeOptions>(options, "equalize");
  RequireValid(o.Check());
  const auto in = ToMatrixList(demos, "demos");
  EqualizeResult r;
  {
    py::gil_scoped_release release;
    r = Equalize(o, in);
  }
  py::list kept;
  for (const auto& k : r.kept_indices) kept.append(OutInts(k));
  py::dict d;
  d["demos"] = OutList(std::move(r.demos));
  d["kept_indices"] = kept;
  d["length"] = r.length;
  d["unchanged"] = r.status == EqualizeStatus::kUnchanged;
  d["summary"] = r.summary;
  return d;
}

py::dict CodebookBinding(const py::object& frames, const py::object& options) {
  const auto o = ResolveOptions<VqOptions>(options, "vq");
  RequireValid(o.Check());
  const Eigen::MatrixXd f = ToMatrix(frames, "frames");
  VqResult r;
  {
    py::gil_scoped_release release;
    r = TrainCodebook(o, f);
  }
  py::dict d;
  d["codewords"] = Out(std::move(r.codebook.codewords));
  d["labels"] = OutInts(r.labels);
  d["distortion"] = r.distortion;
  d["capped"] = r.status == VqStatus::kCapped;
  d["summary"] = r.summary;
  return d;
}

py::dict SymbolsBinding(const py::object& demos, const py::object& options) {
  StftOptions stft;
  VqOptions vq;
  OptionRegistry registry;
  stft.Describe(registry, "stft");
  vq.Describe(registry, "vq");
  ApplyOptions(registry, options);
  RequireValid(stft.Check());
  RequireValid(vq.Check());
  const auto in = ToMatrixList(demos, "demos");
  SpectralSymbolsResult r;
  {
    py::gil_scoped_release release;
    r = SpectralSymbols(stft, vq, in);
  }
  py::list books, symbols;
  for (auto& c : r.codebooks) books.append(Out(std::move(c.codewords)));
  for (const auto& s : r.symbols) symbols.append(OutInts(s));
  py::dict d;
  d["codebooks"] = books;
  d["symbols"] = symbols;
  d["spectra"] = OutList(std::move(r.spectra));
  d["capped"] = r.capped;
  d["summary"] = r.summary;
  return d;
}

}  // namespace

void BindSignal(py::module_& m) {
  m.def(
      "distance_filter_indices",
      [](const py::object& points, double min_distance_m) {
        DistanceFilterOptions o;
        o.min_distance_m = min_distance_m;
        RequireValid(o.Check());
        return OutInts(DistanceFilterIndices(o, ToMatrix(points, "points")));
      },
      py::arg("points"), py::arg("min_distance_m"),
      "Indices kept by the distance filter (thesis 4.3): a sample closer than min_distance_m "
      "to the last kept one is dropped; first and last always kept.");
  m.def(
      "distance_filter",
      [](const py::object& points, double min_distance_m) {
        DistanceFilterOptions o;
        o.min_distance_m = min_distance_m;
        RequireValid(o.Check());
        return Out(DistanceFilter(o, ToMatrix(points, "points")));
      },
      py::arg("points"), py::arg("min_distance_m"), "The rows the distance filter keeps.");
  m.def("equalize", &EqualizeBinding, py::arg("demos"), py::arg("options") = py::none(),
        "Equalization (thesis 4.3.1) of a list of (n_i, k) arrays to one length N. Options "
        "'equalize.method' (random|arclength|none), 'equalize.target_length', "
        "'equalize.random_seed'. Returns demos, kept_indices, length, unchanged, summary.");
  AddStage("equalize", [] { return DescribeStage<EqualizeOptions>("equalize"); });
  m.def(
      "stft",
      [](const py::object& signal, const py::object& options) {
        const auto o = ResolveOptions<StftOptions>(options, "stft");
        RequireValid(o.Check());
        const Eigen::VectorXd v = ToVector(signal, "signal");
        return Out(StftMagnitude(o, v));
      },
      py::arg("signal"), py::arg("options") = py::none(),
      "|STFT| of one signal (Hamming window, thesis eq. 4.3): (frames, bins). Options "
      "'stft.window_samples', 'stft.hop_samples', 'stft.fft_length'.");
  AddStage("stft", [] { return DescribeStage<StftOptions>("stft"); });
  m.def("train_codebook", &CodebookBinding, py::arg("frames"), py::arg("options") = py::none(),
        "k-means codebook (thesis eq. 4.4) of (n, dim) frames, code words in canonical order. "
        "Returns codewords, labels, distortion, capped, summary.");
  AddStage("vq", [] { return DescribeStage<VqOptions>("vq"); });
  m.def(
      "quantize",
      [](const py::object& codewords, const py::object& frames) {
        Codebook c;
        c.codewords = ToMatrix(codewords, "codewords");
        const Eigen::MatrixXd f = ToMatrix(frames, "frames", c.codewords.cols());
        return OutInts(c.QuantizeRows(f));
      },
      py::arg("codewords"), py::arg("frames"), "Nearest code word of each frame.");
  m.def("spectral_symbols", &SymbolsBinding, py::arg("demos"), py::arg("options") = py::none(),
        "Steps 3-4 of algorithm 4: STFT per axis and one codebook per axis over all demos. "
        "Options of stages 'stft' and 'vq'. Returns codebooks, symbols (per demo: frames x "
        "axes), spectra, capped, summary.");
}

}  // namespace pbdvr::python
