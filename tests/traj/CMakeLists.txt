# Unit tests of module traj: every *_test.cc here goes into one executable (traj_test).
set(_traj_tests
  cluster_test.cc
  distance_test.cc
  learn_test.cc
  selection_test.cc
  trajectory_export_test.cc)
if(_traj_tests AND TARGET pbdvr_traj)
  # pbdvr_synth: tests draw their demonstrations from the ch4 generators.
  pbdvr_add_test(traj_test SOURCES ${_traj_tests} DEPS pbdvr_traj pbdvr_synth)
endif()
