# Trajectory learning (thesis chapter 4) and robot-ready trajectory export.
file(GLOB _traj_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
pbdvr_add_library(traj SOURCES ${_traj_sources}
  DEPS pbdvr_core pbdvr_session pbdvr_signal pbdvr_hmm pbdvr_nurbs)
