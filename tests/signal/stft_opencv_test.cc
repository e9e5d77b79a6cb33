// The STFT against a peer library: OpenCV's cv::dft, which pbdvr used before Eigen's FFT
// module (the program no longer loads OpenCV; this test does).

#include <cmath>
#include <tuple>

#include <opencv2/core.hpp>

#include <gtest/gtest.h>

#include "pbdvr/core/random.h"
#include "pbdvr/signal/stft.h"

namespace pbdvr::signal {
namespace {

// |cv::dft| of each Hamming-windowed, zero-padded frame, one frame per row.
Eigen::MatrixXd OpencvStft(const Eigen::VectorXd& x, const StftOptions& o) {
  const int frames = o.NumFrames(static_cast<int>(x.size())), bins = o.NumBins();
  const Eigen::VectorXd w = HammingWindow(o.window_samples);
  cv::Mat in = cv::Mat::zeros(frames, o.fft_length, CV_64F), spectrum;
  for (int f = 0; f < frames; ++f) {
    for (int k = 0; k < o.window_samples; ++k) {
      in.at<double>(f, k) = w(k) * x(f * o.hop_samples + k);
    }
  }
  cv::dft(in, spectrum, cv::DFT_ROWS | cv::DFT_COMPLEX_OUTPUT);
  Eigen::MatrixXd out(frames, bins);
  for (int f = 0; f < frames; ++f) {
    for (int b = 0; b < bins; ++b) {
      const cv::Vec2d c = spectrum.at<cv::Vec2d>(f, b);
      out(f, b) = std::hypot(c[0], c[1]);
    }
  }
  return out;
}

TEST(StftPeer, MatchesOpencvDft) {
  Rng rng(5);
  Eigen::VectorXd x(400);
  for (int i = 0; i < x.size(); ++i) x(i) = 0.3 * rng.Normal() + std::sin(0.05 * i);
  for (const auto& [w, h, f] :
       {std::tuple{20, 10, 30}, std::tuple{20, 10, 20}, std::tuple{32, 16, 64},
        std::tuple{31, 7, 31}, std::tuple{50, 25, 150}}) {
    StftOptions o;
    o.window_samples = w;
    o.hop_samples = h;
    o.fft_length = f;
    const Eigen::MatrixXd ours = StftMagnitude(o, x), theirs = OpencvStft(x, o);
    ASSERT_EQ(ours.rows(), theirs.rows());
    ASSERT_EQ(ours.cols(), theirs.cols());
    EXPECT_LT((ours - theirs).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + theirs.cwiseAbs().maxCoeff()))
        << w << " " << h << " " << f;
  }
}

}  // namespace
}  // namespace pbdvr::signal
