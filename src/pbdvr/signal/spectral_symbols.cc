#include "pbdvr/signal/spectral_symbols.h"

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"

namespace pbdvr::signal {

SpectralSymbolsResult SpectralSymbols(const StftOptions& stft, const VqOptions& vq,
                                      const std::vector<Eigen::MatrixXd>& demos) {
  if (std::string why = stft.Check(); !why.empty()) Fail("stft: {}", why);
  if (std::string why = vq.Check(); !why.empty()) Fail("vector quantization: {}", why);
  if (demos.empty()) Fail("spectral symbols: no demonstration given");
  const Eigen::Index axes = demos[0].cols();
  if (axes == 0) Fail("spectral symbols: demos have no column");
  const int bins = stft.NumBins();
  // spectrograms[d][a]: frames x bins.
  std::vector<std::vector<Eigen::MatrixXd>> spectrograms;
  int total = 0;
  for (size_t d = 0; d < demos.size(); ++d) {
    if (demos[d].cols() != axes) {
      Fail("spectral symbols: demo {} has {} columns, demo 0 has {}", d, demos[d].cols(), axes);
    }
    if (stft.NumFrames(static_cast<int>(demos[d].rows())) == 0) {
      Fail("spectral symbols: demo {} has {} samples, fewer than one STFT window of {}", d,
           demos[d].rows(), stft.window_samples);
    }
    if (!demos[d].allFinite()) Fail("spectral symbols: demo {} holds a non-finite value", d);
    spectrograms.push_back(StftPerAxis(stft, demos[d]));
    total += static_cast<int>(spectrograms.back()[0].rows());
  }
  SpectralSymbolsResult result;
  result.num_frames_total = total;
  for (size_t d = 0; d < demos.size(); ++d) {
    const Eigen::Index frames = spectrograms[d][0].rows();
    result.symbols.emplace_back(frames, axes);
    Eigen::MatrixXd spectra(frames, axes * bins);
    for (Eigen::Index a = 0; a < axes; ++a)
      spectra.middleCols(a * bins, bins) = spectrograms[d][static_cast<size_t>(a)];
    result.spectra.push_back(std::move(spectra));
  }
  for (Eigen::Index a = 0; a < axes; ++a) {
    Eigen::MatrixXd pooled(total, bins);
    Eigen::Index row = 0;
    for (const auto& s : spectrograms) {
      pooled.middleRows(row, s[static_cast<size_t>(a)].rows()) = s[static_cast<size_t>(a)];
      row += s[static_cast<size_t>(a)].rows();
    }
    VqOptions axis_vq = vq;
    axis_vq.random_seed = Rng::Derive(vq.random_seed, static_cast<uint64_t>(a)).NextU64();
    VqResult vr = TrainCodebook(axis_vq, pooled);
    result.capped = result.capped || vr.status == VqStatus::kCapped;
    row = 0;
    for (size_t d = 0; d < demos.size(); ++d) {
      for (Eigen::Index f = 0; f < result.symbols[d].rows(); ++f) {
        result.symbols[d](f, a) = vr.labels[static_cast<size_t>(row++)];
      }
    }
    result.codebooks.push_back(std::move(vr.codebook));
  }
  std::string sizes;
  for (const auto& c : result.codebooks)
    sizes += (sizes.empty() ? "" : "/") + std::to_string(c.size());
  result.summary =
      fmt::format("{} demos -> {} STFT frames of {} bins per axis, codebooks of {} code words",
                  demos.size(), total, bins, sizes);
  return result;
}

}  // namespace pbdvr::signal
