# Unit tests of module traj: every *_test.cc here goes into one executable (traj_test).
file(GLOB _traj_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(_traj_tests AND TARGET pbdvr_traj)
  # pbdvr_synth: tests draw their demonstrations from the ch4 generators.
  pbdvr_add_test(traj_test SOURCES ${_traj_tests} DEPS pbdvr_traj pbdvr_synth)
endif()
