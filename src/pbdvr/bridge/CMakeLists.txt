# The robot execution bridge (thesis 3.1.4, the Manipulator interface): a small length-prefixed
# JSON protocol over TCP (docs/bridge.md), a simulated robot server on the robot library's
# kinematics, and the client that executes a program that passed `simulate`.
pbdvr_add_library(bridge
  SOURCES protocol.cc robot_server.cc execute.cc
  DEPS pbdvr_core pbdvr_robot Threads::Threads)
