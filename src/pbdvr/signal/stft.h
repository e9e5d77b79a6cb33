#pragma once
// Short-time Fourier transform per axis (thesis section 4.3.2.1, eq. 4.3): each Cartesian
// component of an equalized trajectory is cut into frames of `window_samples` samples (Hamming
// window, 50% overlap) and each frame's magnitude spectrum becomes one feature vector.
//
// The thesis's "16-dimensional vectors": with a 20-sample window the thesis reports
// 16-dimensional spectra per frame. The one-sided spectrum of a real frame zero-padded to an
// FFT length of F has floor(F/2)+1 bins, so 16 bins means F = 30 (or 31); F = 20 (no padding)
// would give 11 and F = 32 would give 17. We therefore default to fft_length = 30: the 20
// windowed samples are zero-padded to 30 and bins 0..15 (DC to 15/30 of the sampling rate)
// are kept, nothing discarded. (A different reading, 16 = number of frames, does not fit:
// 159 samples give 14 frames at hop 10.) All three numbers are options.
//
// Frames: frame f covers samples [f*hop, f*hop + window); the number of frames is
// floor((T - window) / hop) + 1 (MATLAB specgram's count; trailing samples that do not fill a
// window are not used). The DFT is Eigen's FFT module (KISS FFT); the tests compare it with the
// definition and with OpenCV's cv::dft.

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/core/options.h"

namespace pbdvr::signal {

struct StftOptions {
  int window_samples = 20;  // Hamming window length (thesis: 20 points)
  int hop_samples = 10;     // frame advance; 10 = 50% overlap of a 20-sample window
  int fft_length = 30;      // frames are zero-padded to this length; bins = fft_length/2 + 1

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
  int NumBins() const { return fft_length / 2 + 1; }
  // 0 when num_samples < window_samples.
  int NumFrames(int num_samples) const;
};

// The symmetric Hamming window of MATLAB's hamming(n): w(k) = 0.54 - 0.46 cos(2 pi k / (n-1)),
// k = 0..n-1 (w = 1 for n = 1).
Eigen::VectorXd HammingWindow(int n);

// |DFT| of each windowed frame of one signal: NumFrames(T) x NumBins() (row = frame). Throws
// pbdvr::Error when the signal is shorter than one window or holds non-finite values.
Eigen::MatrixXd StftMagnitude(const StftOptions& options,
                              const Eigen::Ref<const Eigen::VectorXd>& signal);

// One spectrogram per column of `samples` (T x axes), each NumFrames(T) x NumBins().
std::vector<Eigen::MatrixXd> StftPerAxis(const StftOptions& options,
                                         const Eigen::Ref<const Eigen::MatrixXd>& samples);

}  // namespace pbdvr::signal
