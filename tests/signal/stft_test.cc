#include "pbdvr/signal/stft.h"

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"

namespace pbdvr::signal {
namespace {

TEST(Hamming, MatchesMatlab) {
  // MATLAB: hamming(5)' = [0.08 0.54 1 0.54 0.08]; hamming(4)' = [0.08 0.77 0.77 0.08].
  const Eigen::VectorXd w5 = HammingWindow(5), w4 = HammingWindow(4);
  const double e5[] = {0.08, 0.54, 1.0, 0.54, 0.08}, e4[] = {0.08, 0.77, 0.77, 0.08};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(w5(k), e5[k], 1e-15);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(w4(k), e4[k], 1e-15);
  EXPECT_DOUBLE_EQ(HammingWindow(1)(0), 1.0);
  const Eigen::VectorXd w20 = HammingWindow(20);
  for (int k = 0; k < 20; ++k) {
    EXPECT_NEAR(w20(k), w20(19 - k), 1e-15);  // symmetric
    EXPECT_NEAR(w20(k), 0.54 - 0.46 * std::cos(2 * std::numbers::pi * k / 19), 1e-15);
  }
  EXPECT_THROW(HammingWindow(0), Error);
}

// |sum_k w_k x_{f*hop+k} e^{-2 pi i b k / F}| by the O(N^2) definition.
Eigen::MatrixXd DirectStft(const Eigen::VectorXd& x, int window, int hop, int fft) {
  const int frames = (static_cast<int>(x.size()) - window) / hop + 1, bins = fft / 2 + 1;
  Eigen::MatrixXd out(frames, bins);
  for (int f = 0; f < frames; ++f) {
    for (int b = 0; b < bins; ++b) {
      std::complex<double> acc = 0.0;
      for (int k = 0; k < window; ++k) {
        const double w =
            window == 1 ? 1.0 : 0.54 - 0.46 * std::cos(2 * std::numbers::pi * k / (window - 1));
        acc += w * x(f * hop + k) * std::polar(1.0, -2 * std::numbers::pi * b * k / fft);
      }
      out(f, b) = std::abs(acc);
    }
  }
  return out;
}

StftOptions Options(int window, int hop, int fft) {
  StftOptions opt;
  opt.window_samples = window;
  opt.hop_samples = hop;
  opt.fft_length = fft;
  return opt;
}

Eigen::VectorXd NoisyRamp(int n, uint64_t seed) {
  Rng rng(seed);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = rng.Normal() + 0.01 * i;
  return x;
}

// Every FFT length from 1 to 64 and some longer ones, so each of KISS FFT's paths is taken:
// lengths divisible by 4 (its real-input path), the radix-2, 3, 4 and 5 butterflies and the
// generic one for prime factors (7, 11, 31, 97, 127).
TEST(Stft, EqualsDirectDft) {
  const Eigen::VectorXd x = NoisyRamp(300, 11);
  std::vector<std::tuple<int, int, int>> cases = {{20, 10, 30}, {20, 5, 32},    {16, 8, 17},
                                                  {97, 50, 97}, {100, 50, 127}, {60, 30, 210}};
  for (int f = 1; f <= 64; ++f) cases.emplace_back(std::min(f, 20), 10, f);
  for (const auto& [w, h, f] : cases) {
    const Eigen::MatrixXd s = StftMagnitude(Options(w, h, f), x);
    const Eigen::MatrixXd ref = DirectStft(x, w, h, f);
    ASSERT_EQ(s.rows(), ref.rows());
    ASSERT_EQ(s.cols(), ref.cols());
    EXPECT_LT((s - ref).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + ref.cwiseAbs().maxCoeff()))
        << w << " " << h << " " << f;
  }
}

TEST(Stft, ThesisDefaultsGiveSixteenBins) {
  StftOptions opt;
  EXPECT_EQ(opt.NumBins(), 16);
  EXPECT_EQ(opt.NumFrames(159), 14);
  EXPECT_EQ(opt.NumFrames(20), 1);
  EXPECT_EQ(opt.NumFrames(19), 0);
  const Eigen::MatrixXd s = StftMagnitude(opt, Eigen::VectorXd::LinSpaced(159, 0.0, 1.0));
  EXPECT_EQ(s.rows(), 14);
  EXPECT_EQ(s.cols(), 16);
}

TEST(Stft, SinusoidPeaksAtItsBin) {
  // A cosine at exactly bin 5 of a 30-point FFT, analysed with a 30-sample window.
  const StftOptions opt = Options(30, 15, 30);
  Eigen::VectorXd x(90);
  for (int i = 0; i < 90; ++i) x(i) = std::cos(2 * std::numbers::pi * 5 * i / 30.0);
  const Eigen::MatrixXd s = StftMagnitude(opt, x);
  for (int f = 0; f < s.rows(); ++f) {
    Eigen::Index peak = 0;
    s.row(f).maxCoeff(&peak);
    EXPECT_EQ(peak, 5);
  }
}

TEST(Stft, PerAxisAndBadInput) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Random(50, 3);
  const auto spectra = StftPerAxis(StftOptions{}, p);
  ASSERT_EQ(spectra.size(), 3u);
  EXPECT_EQ(spectra[2], StftMagnitude(StftOptions{}, p.col(2)));
  EXPECT_THROW(StftMagnitude(StftOptions{}, Eigen::VectorXd::Zero(19)), Error);
  Eigen::VectorXd nan = Eigen::VectorXd::Zero(40);
  nan(7) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(StftMagnitude(StftOptions{}, nan), Error);
  StftOptions bad;
  bad.fft_length = 10;
  EXPECT_FALSE(bad.Check().empty());
}

}  // namespace
}  // namespace pbdvr::signal
