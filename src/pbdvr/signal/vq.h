#pragma once
// Vector quantization by k-means (thesis section 4.3.2.1, eq. 4.4, algorithm 3): k-means++
// starts, Lloyd's loop until no assignment changes (kmeans.h: exact, with Hamerly's bounds),
// several attempts from seeds derived from random_seed, the most compact kept. Attempts (and
// the codebooks of several axes) run on the cores `--threads` allows; each writes only its
// own result, so the codebook does not depend on the thread count. (OpenCV's cv::kmeans did
// this before: it compares every frame with every centre in every iteration, in float, on
// its own thread pool with one global RNG; 1,000 demos x 500 samples took 13 s.) The code words are
// then put in a canonical order, increasing Euclidean norm with ties broken by lexicographic order
// of the coordinates, so that the symbol of a frame does not depend on the random start (and
// neighbouring symbols mean spectra of similar energy, which is what the thesis's Gaussians over
// symbol indices rely on). When the data hold fewer distinct frames than the requested codebook
// size, the codebook is capped to the distinct frames themselves (exactly, no k-means) with a
// pbdvr::Warn.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pbdvr/core/options.h"

namespace pbdvr::signal {

struct VqOptions {
  int codebook_size = 64;    // L, code words per axis (thesis: 64)
  int attempts = 5;          // k-means restarts; the most compact result is kept
  int max_iterations = 100;  // per attempt
  double epsilon = 1e-6;     // an attempt stops when centres move less than this
  uint64_t random_seed = 1;  // seeds the k-means++ starts (attempt a: a stream derived from it)

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct Codebook {
  Eigen::MatrixXd codewords;  // L x dim, canonical order (row l is symbol l)

  int size() const { return static_cast<int>(codewords.rows()); }
  int dim() const { return static_cast<int>(codewords.cols()); }
  // Index of the nearest code word (squared Euclidean; ties to the lower index).
  int Quantize(const Eigen::Ref<const Eigen::VectorXd>& frame) const;
  // One symbol per row of `frames` (rows x dim).
  std::vector<int> QuantizeRows(const Eigen::Ref<const Eigen::MatrixXd>& frames) const;
};

enum class VqStatus { kOk, kCapped };
// The status as a name in lower snake case (e.g. "capped"); empty for a value outside the enum.
std::string_view ToString(VqStatus status);

struct VqResult {
  Codebook codebook;
  std::vector<int> labels;          // symbol of each training frame (nearest canonical code word)
  double distortion = 0.0;          // J of eq. 4.4 with the final code words and labels
  int requested_size = 0;           // options.codebook_size
  VqStatus status = VqStatus::kOk;  // kCapped: fewer distinct frames than requested
  std::string message;
  std::string summary;
};

// Trains a codebook on `frames` (one row per frame). Throws pbdvr::Error when there is no
// frame or a value is not finite.
VqResult TrainCodebook(const VqOptions& options, const Eigen::Ref<const Eigen::MatrixXd>& frames);

// Several codebooks at once (one per set of frames, set s seeded by seeds[s] in place of
// options.random_seed), all their attempts spread over the cores together.
std::vector<VqResult> TrainCodebooks(const VqOptions& options,
                                     const std::vector<Eigen::MatrixXd>& frame_sets,
                                     const std::vector<uint64_t>& seeds);

// Plain k-means with the same conventions (canonical order, distinct-point cap, seeded), for
// other modules (HMM mixture initialisation). k >= 1; returns centres (k' x dim, k' <= k) and
// labels (one per row).
struct KMeansResult {
  Eigen::MatrixXd centers;
  std::vector<int> labels;
  double distortion = 0.0;
};
KMeansResult KMeans(const Eigen::Ref<const Eigen::MatrixXd>& points, int k, int attempts,
                    int max_iterations, uint64_t seed, double epsilon = 1e-6);
// The same for several point sets (set s seeded by seeds[s]).
std::vector<KMeansResult> KMeansBatch(const std::vector<Eigen::MatrixXd>& sets, int k, int attempts,
                                      int max_iterations, const std::vector<uint64_t>& seeds,
                                      double epsilon = 1e-6);

// Number of distinct rows (exact comparison).
int CountDistinctRows(const Eigen::Ref<const Eigen::MatrixXd>& points);

}  // namespace pbdvr::signal
