#pragma once
// The workspace of thesis 4.4 experiments 1-3 (generic_ch4_exp1.cc, ch4_nurbs.cc): the working
// plane and two static obstacles, a box and a cylinder. datasets/scenes/ch4-exp1.json and
// ch4-exp3.json are these scenes written out (tests/synth/generators_test.cc checks it); the
// thesis report simulates the robot in those files.

#include "pbdvr/scene/scene.h"

namespace pbdvr::synth {

// Experiment 1 (and 2): table, obstacle_box and obstacle_cylinder. Experiment 3: table and
// obstacle_box (the demonstration goes through the box). The table's centre is (0.3, 0, 0), so
// that a robot base at x = -0.3 stands beside it (the simulation runs in the demonstration's
// scene, thesis 3.1.4). The graspable box is not part of the workspace: the ch4-exp1 session
// adds it at the pick position.
scene::Scene Ch4NurbsScene(int experiment);

}  // namespace pbdvr::synth
