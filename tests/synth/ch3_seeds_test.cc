// Thesis 3.1.6 experiments 1-3 recognised as their ground truth on seeds 1..5. The slow suite
// (ch3_seeds_slow_test.cc, Release only) runs seeds 1..100; here the few seeds are what the
// sanitizer build runs, where one seed costs about 6 s.

#include "ch3_seeds.h"

namespace pbdvr::synth {
namespace {

TEST(Ch3Seeds, EveryExperimentRecognisedOnSeeds1To5) { testing::ExpectCh3SeedsRecognised(1, 5); }

// The two seeds of issue 14: the yellow box grasped for 50 ms (8 ms) at the start of its pick,
// the grasp lost ("the thumb does not touch"), the box left in mid-air.
TEST(Ch3Seeds, ShortSpuriousGraspsAreDebounced) {
  EXPECT_EQ(testing::Ch3Mismatch("ch3-exp2", 8), "");
  EXPECT_EQ(testing::Ch3Mismatch("ch3-exp2", 14), "");
}

}  // namespace
}  // namespace pbdvr::synth
