#pragma once
// Task programs in the CLI (pbdvr simulate, pbdvr execute).

#include "pbdvr/robot/sim/program_sim.h"
#include "pbdvr/robot/sim/simulate.h"

namespace pbdvr::cli {

// A program of the thesis's assembly workspaces (ch3-*, datasets/scenes/ch3-*.json) with every
// simulate.base_* at 0 runs with the robot at the documented placement (program.placement
// thesis): the robot library knows no thesis names, so the CLI decides.
void ChooseProgramPlacement(const robot::TaskProgram& program,
                            const robot::SimulateOptions& simulate,
                            robot::ProgramSimOptions* options);

}  // namespace pbdvr::cli
