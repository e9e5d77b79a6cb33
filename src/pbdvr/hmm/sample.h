#pragma once
// Drawing state paths and observations from a model (for tests, benchmarks and synthetic
// data), deterministic given the pbdvr::Rng.

#include <vector>

#include <Eigen/Core>

#include "pbdvr/core/random.h"
#include "pbdvr/hmm/model.h"

namespace pbdvr::hmm {

struct GmmSample {
  std::vector<int> states;  // T
  Eigen::MatrixXd obs;      // T x dim
};
struct DiscreteSample {
  std::vector<int> states;
  Eigen::MatrixXi obs;  // T x streams
};

GmmSample SampleGmmHmm(const GaussianMixtureHmm& model, int length, Rng& rng);
DiscreteSample SampleDiscreteHmm(const DiscreteHmm& model, int length, Rng& rng);

}  // namespace pbdvr::hmm
