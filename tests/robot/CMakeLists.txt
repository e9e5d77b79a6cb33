pbdvr_add_test(robot_test SOURCES kinematics_test.cc simulate_test.cc DEPS pbdvr_robot)
