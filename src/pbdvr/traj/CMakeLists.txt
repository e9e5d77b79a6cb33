# Trajectory learning (thesis chapter 4) and robot-ready trajectory export.
set(_traj_sources
  cluster.cc distance.cc distance_kernels.cc learn.cc selection.cc trajectory_export.cc)
set(_traj_deps pbdvr_core)
foreach(m session signal hmm nurbs)
  if(TARGET pbdvr_${m})
    list(APPEND _traj_deps pbdvr_${m})
  endif()
endforeach()
pbdvr_add_library(traj SOURCES ${_traj_sources} DEPS ${_traj_deps})
