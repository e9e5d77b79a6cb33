#pragma once
// Steps 3-4 of the thesis's algorithm 4 for a set of equalized demonstrations: STFT of each
// axis, then one codebook per axis trained on the frames of all the demos together (so a
// symbol means the same spectrum in every demo), then each frame mapped to its code words: a
// demo becomes a sequence of 3-vectors of symbols (the thesis's observation vectors O).

#include <vector>

#include <Eigen/Core>

#include "pbdvr/signal/stft.h"
#include "pbdvr/signal/vq.h"

namespace pbdvr::signal {

struct SpectralSymbolsResult {
  std::vector<Codebook> codebooks;  // one per axis
  // Per demo: NumFrames x axes symbols (0 .. codebook size - 1).
  std::vector<Eigen::MatrixXi> symbols;
  // Per demo: NumFrames x (axes * bins) magnitude spectra, axis-major (axis 0 bins first);
  // the observations of the "continuous" HMM mode.
  std::vector<Eigen::MatrixXd> spectra;
  int num_frames_total = 0;
  bool capped = false;  // some axis had fewer distinct frames than the codebook size
  std::string summary;
};

// The demos may have different lengths (each needs at least one window). Axis a's codebook
// uses the seed Rng::DeriveU64(vq.random_seed, a). Throws pbdvr::Error on empty input, a
// demo shorter than one window, different column counts or non-finite values.
SpectralSymbolsResult SpectralSymbols(const StftOptions& stft, const VqOptions& vq,
                                      const std::vector<Eigen::MatrixXd>& demos);

}  // namespace pbdvr::signal
