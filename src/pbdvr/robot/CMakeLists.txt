pbdvr_add_library(robot
  SOURCES kinematics.cc model.cc simulate.cc
  DEPS pbdvr_core pbdvr_scene)
target_compile_definitions(pbdvr_robot PRIVATE PBDVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
