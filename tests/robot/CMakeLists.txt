set(_robot_tests
  floor_map_test.cc
  gripper_test.cc
  ik_test.cc
  kinematics_test.cc
  mobile_base_test.cc
  mobile_plan_test.cc
  model_test.cc
  program_sim_test.cc
  repair_test.cc
  simulate_test.cc
  urdf_test.cc)
pbdvr_add_test(robot_test SOURCES ${_robot_tests} DEPS pbdvr_robot)
