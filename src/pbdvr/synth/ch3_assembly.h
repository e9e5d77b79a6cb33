#pragma once
// Thesis chapter 3.1 experiments (assembly in a block world): the scenes and their ground truth,
// shared by the generators `ch3-exp1..3`, the report and the tests. The shipped scene files
// datasets/scenes/ch3-*.json are these scenes written out.

#include <string>
#include <vector>

#include "pbdvr/scene/scene.h"

namespace pbdvr::synth {

// The expected recognition of one operation.
struct Ch3Operation {
  std::string type;    // "PickAndPlaceOnTable", "PickAndPlaceOnObj", "PegInHole"
  std::string object;  // grasped object
  std::string target;  // support or container ("" on the table)
};

// experiment 1..3; `simulation` gives experiment 3's different simulation-workspace layout.
scene::Scene Ch3Scene(int experiment, bool simulation = false);
std::vector<Ch3Operation> Ch3GroundTruth(int experiment);

}  // namespace pbdvr::synth
