# Robot models (arms, grippers, mobile base), kinematics, IK, planning (OMPL), simulation.
# One library in sub-folders by what they hold, in this order; a sub-folder includes only the
# ones before it (mobile and sim do not use each other):
#   common/   helpers of the model-file readers (model_files) and the interface of the OMPL
#             plugin (ompl_plugin_api.h, used by mobile/ and repair/)
#   gripper/  gripper models and finger kinematics
#   arm/      the arm model (DH JSON, URDF), kinematics and IK, capsules, model info, IK along
#             a path
#   mobile/   the mobile base, floor maps, Algorithm 2 plans and their OMPL replanning
#   sim/      trajectory and task-program simulation checks
#   repair/   repair of colliding trajectories (uses sim/)
set(_robot_sources
  common/model_files.cc
  gripper/gripper.cc
  arm/capsules.cc arm/ik_trajectory.cc arm/kinematics.cc arm/model.cc arm/model_info.cc
  arm/urdf.cc
  mobile/floor_map.cc mobile/mobile_base.cc mobile/mobile_plan.cc mobile/mobile_plan_io.cc
  mobile/mobile_replan.cc
  sim/program_sim.cc sim/program_sim_io.cc sim/simulate.cc
  repair/repair.cc repair/repair_io.cc)
pbdvr_add_library(robot SOURCES ${_robot_sources}
  DEPS pbdvr_core pbdvr_scene pbdvr_nurbs pbdvr_task pbdvr_traj)
# OMPL (with ODE, Boost serialization and filesystem, libccd) loads only in processes that
# plan: the plugin libpbdvr_ompl.so (pbdvr/core/plugin.h; the seeded RRT-Connect plans of
# repair/ and mobile/, common/ompl_rrt.h) alone links it.
pbdvr_add_plugin(ompl FOR robot SOURCES common/ompl_plugin.cc common/ompl_rrt.cc
  LIBS pbdvr::ompl)
# urdfdom stays private: none of its types appears in a public header.
target_link_libraries(pbdvr_robot PRIVATE pbdvr::urdfdom)
target_compile_definitions(pbdvr_robot PRIVATE PBDVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
