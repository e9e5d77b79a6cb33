#include "pbdvr/signal/spectral_symbols.h"

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/parallel.h"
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
  for (size_t d = 0; d < demos.size(); ++d) {
    if (demos[d].cols() != axes) {
      Fail("spectral symbols: demo {} has {} columns, demo 0 has {}", d, demos[d].cols(), axes);
    }
    if (stft.NumFrames(static_cast<int>(demos[d].rows())) == 0) {
      Fail("spectral symbols: demo {} has {} samples, fewer than one STFT window of {}", d,
           demos[d].rows(), stft.window_samples);
    }
    if (!demos[d].allFinite()) Fail("spectral symbols: demo {} holds a non-finite value", d);
  }
  // spectrograms[d][a]: frames x bins; one demo per task.
  std::vector<std::vector<Eigen::MatrixXd>> spectrograms(demos.size());
  ParallelFor(demos.size(), [&](size_t d) { spectrograms[d] = StftPerAxis(stft, demos[d]); });
  int total = 0;
  for (const auto& s : spectrograms) total += static_cast<int>(s[0].rows());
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
  // One codebook per axis over the frames of every demo, the axes trained together.
  std::vector<Eigen::MatrixXd> pooled(static_cast<size_t>(axes));
  std::vector<uint64_t> seeds;
  for (Eigen::Index a = 0; a < axes; ++a) {
    Eigen::MatrixXd& p = pooled[static_cast<size_t>(a)];
    p.resize(total, bins);
    Eigen::Index row = 0;
    for (const auto& s : spectrograms) {
      p.middleRows(row, s[static_cast<size_t>(a)].rows()) = s[static_cast<size_t>(a)];
      row += s[static_cast<size_t>(a)].rows();
    }
    seeds.push_back(Rng::DeriveU64(vq.random_seed, static_cast<uint64_t>(a)));
  }
  std::vector<VqResult> codebooks = TrainCodebooks(vq, pooled, seeds);
  for (Eigen::Index a = 0; a < axes; ++a) {
    VqResult& vr = codebooks[static_cast<size_t>(a)];
    result.capped = result.capped || vr.status == VqStatus::kCapped;
    Eigen::Index row = 0;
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
