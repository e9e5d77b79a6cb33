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
# OMPL (with ODE, Boost serialization and filesystem, libccd) and urdfdom (with TinyXML and
# console_bridge) load only in processes that plan or read a URDF file: plugins
# (pbdvr/core/plugin.h) that alone link them. pbdvr_robot links neither.
#   libpbdvr_ompl.so  the seeded RRT-Connect plans of repair/ and mobile/ (common/ompl_rrt.h)
#   libpbdvr_urdf.so  urdf::parseURDF into a plain tree for arm/urdf.cc
pbdvr_add_plugin(ompl FOR robot SOURCES common/ompl_plugin.cc common/ompl_rrt.cc
  LIBS pbdvr::ompl)
pbdvr_add_plugin(urdf FOR robot SOURCES arm/urdf_plugin.cc LIBS pbdvr::urdfdom)
target_compile_definitions(pbdvr_robot PRIVATE PBDVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
