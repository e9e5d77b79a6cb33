# Robot models (arms, grippers, mobile base), kinematics, IK, planning (OMPL), simulation.
set(_robot_sources
  capsules.cc floor_map.cc gripper.cc ik_trajectory.cc kinematics.cc mobile_base.cc mobile_plan.cc
  mobile_plan_io.cc mobile_replan.cc model.cc model_files.cc model_info.cc ompl_rrt.cc
  program_sim.cc program_sim_io.cc repair.cc repair_io.cc simulate.cc urdf.cc)
pbdvr_add_library(robot SOURCES ${_robot_sources}
  DEPS pbdvr_core pbdvr_scene pbdvr_nurbs pbdvr_task pbdvr_traj)
# OMPL, urdfdom and FCL stay private: none of their types appears in a public header.
target_link_libraries(pbdvr_robot PRIVATE pbdvr::ompl pbdvr::urdfdom fcl)
target_compile_definitions(pbdvr_robot PRIVATE PBDVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
