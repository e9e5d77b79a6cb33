#pragma once
// Thesis chapter 6 as the devices record it: the peg-in-hole scene (datasets/scenes/
// ch6-peg-in-hole.json is this scene written out) and the generator `ch6-devices`.

#include "pbdvr/guidance/fixture_monitor.h"
#include "pbdvr/scene/grasping.h"
#include "pbdvr/scene/scene.h"

namespace pbdvr::synth {

// Table, peg (cylinder r = 12 mm) and container 0.90 m apart (h of thesis 6.3.2), the hole's
// inner radius that of I_D 5.81 with alpha 1.
scene::Scene Ch6PegInHoleScene();

// The grasp options the demonstration environment runs the task with (`capture --fixtures`
// and `ch6-devices` alike): the defaults, and the peg back at its start 1 s after a release.
scene::GraspOptions Ch6GraspOptions();

}  // namespace pbdvr::synth
