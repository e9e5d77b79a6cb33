# In the sub-folders of src/pbdvr/robot, one test file per source file it tests.
set(_robot_tests
  arm/ik_test.cc
  arm/kinematics_test.cc
  arm/model_test.cc
  arm/urdf_plugin_test.cc
  arm/urdf_test.cc
  common/ompl_plugin_test.cc
  gripper/gripper_test.cc
  mobile/floor_map_test.cc
  mobile/mobile_base_test.cc
  mobile/mobile_plan_test.cc
  sim/program_sim_test.cc
  sim/simulate_test.cc
  repair/repair_test.cc)
pbdvr_add_test(robot_test SOURCES ${_robot_tests} DEPS pbdvr_robot)
