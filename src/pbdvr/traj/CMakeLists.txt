# Trajectory learning (thesis chapter 4) and robot-ready trajectory export.
file(GLOB _traj_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
set(_traj_deps pbdvr_core)
foreach(m session signal hmm nurbs)
  if(TARGET pbdvr_${m})
    list(APPEND _traj_deps pbdvr_${m})
  endif()
endforeach()
pbdvr_add_library(traj SOURCES ${_traj_sources} DEPS ${_traj_deps})
