#include "cli_programs.h"

namespace pbdvr::cli {

void ChooseProgramPlacement(const robot::TaskProgram& program,
                            const robot::SimulateOptions& simulate,
                            robot::ProgramSimOptions* options) {
  const bool base_unset = simulate.base_x_m == 0 && simulate.base_y_m == 0 &&
                          simulate.base_z_m == 0 && simulate.base_yaw_deg == 0;
  if (base_unset && program.workspace.starts_with("ch3-"))
    options->placement = robot::BasePlacement::kThesis;
}

}  // namespace pbdvr::cli
