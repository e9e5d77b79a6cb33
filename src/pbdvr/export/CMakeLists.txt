# Exports to other tools' formats: MCAP with ROS 2 messages (Foxglove, rosbag2), and robot
# controller programs (ROS 2 JointTrajectory YAML, URScript). zstd, lz4 and zlib (CRC-32) stay
# private to the library.
pbdvr_add_library(export
  SOURCES cdr.cc ros2_messages.cc mcap_writer.cc mcap_export.cc controller_programs.cc
  DEPS pbdvr_core pbdvr_session pbdvr_scene pbdvr_robot pbdvr_traj pbdvr_grasp)
target_link_libraries(pbdvr_export PRIVATE pbdvr::zstd pbdvr::lz4 pbdvr::zlib)
