#include "pbdvr/signal/stft.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include <unsupported/Eigen/FFT>

#include "pbdvr/core/error.h"

namespace pbdvr::signal {

std::string StftOptions::Check() const {
  if (window_samples < 1) return "window_samples must be >= 1";
  if (hop_samples < 1) return "hop_samples must be >= 1";
  if (fft_length < window_samples) return "fft_length must be >= window_samples";
  return {};
}

void StftOptions::Describe(OptionRegistry& registry, std::string_view section) {
  registry.Add(section, "window_samples", &window_samples,
               "Hamming window length in samples (thesis: 20)");
  registry.Add(section, "hop_samples", &hop_samples,
               "frame advance in samples (10 = 50% overlap of a 20-sample window)");
  registry.Add(section, "fft_length", &fft_length,
               "FFT length (frames zero-padded); fft_length/2+1 bins (30 -> the thesis's 16)");
}

int StftOptions::NumFrames(int num_samples) const {
  if (num_samples < window_samples) return 0;
  return (num_samples - window_samples) / hop_samples + 1;
}

Eigen::VectorXd HammingWindow(int n) {
  if (n < 1) Fail("Hamming window length must be >= 1 (got {})", n);
  Eigen::VectorXd w(n);
  if (n == 1) {
    w(0) = 1.0;
    return w;
  }
  for (int k = 0; k < n; ++k) w(k) = 0.54 - 0.46 * std::cos(2.0 * std::numbers::pi * k / (n - 1));
  return w;
}

Eigen::MatrixXd StftMagnitude(const StftOptions& options,
                              const Eigen::Ref<const Eigen::VectorXd>& signal) {
  if (std::string why = options.Check(); !why.empty()) Fail("stft: {}", why);
  const int t = static_cast<int>(signal.size());
  const int frames = options.NumFrames(t);
  if (frames == 0) {
    Fail("stft: a signal of {} samples is shorter than one window of {} samples", t,
         options.window_samples);
  }
  if (!signal.allFinite()) Fail("stft: the signal holds a non-finite value");
  const Eigen::VectorXd window = HammingWindow(options.window_samples);
  const int bins = options.NumBins();
  // Eigen's FFT module (KISS FFT, header-only): OpenCV's cv::dft gave the same spectra but cost
  // every process that computes one 13 ms to load OpenCV's 20 libraries. HalfSpectrum: only the
  // fft_length/2 + 1 bins of the one-sided spectrum are written.
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  const int n = options.fft_length;
  std::vector<double> frame(static_cast<size_t>(n), 0.0);  // zero-padded past the window
  std::vector<std::complex<double>> spectrum(static_cast<size_t>(n));
  Eigen::MatrixXd out(frames, bins);
  for (int f = 0; f < frames; ++f) {
    for (int k = 0; k < options.window_samples; ++k) {
      frame[k] = window(k) * signal(f * options.hop_samples + k);
    }
    if (n == 1) {
      spectrum[0] = frame[0];  // Eigen 3.4's KISS FFT crashes on a length of 1
    } else {
      fft.fwd(spectrum.data(), frame.data(), n);
    }
    for (int b = 0; b < bins; ++b) out(f, b) = std::abs(spectrum[b]);
  }
  return out;
}

std::vector<Eigen::MatrixXd> StftPerAxis(const StftOptions& options,
                                         const Eigen::Ref<const Eigen::MatrixXd>& samples) {
  std::vector<Eigen::MatrixXd> out;
  for (Eigen::Index a = 0; a < samples.cols(); ++a) {
    out.push_back(StftMagnitude(options, samples.col(a)));
  }
  return out;
}

}  // namespace pbdvr::signal
