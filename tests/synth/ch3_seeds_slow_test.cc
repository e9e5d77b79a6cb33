// Thesis 3.1.6 experiments 1-3 recognised as their ground truth on seeds 1..100 (label slow).

#include "ch3_seeds.h"

namespace pbdvr::synth {
namespace {

TEST(Ch3SeedsSlow, EveryExperimentRecognisedOnSeeds1To100) {
  testing::ExpectCh3SeedsRecognised(1, 100);
}

}  // namespace
}  // namespace pbdvr::synth
