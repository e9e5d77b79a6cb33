# Synthetic data for every thesis experiment: uses any module listed before it.
set(_synth_sources
  ch3_assembly.cc ch3_mobile.cc ch4_learning.cc ch4_nurbs.cc ch5_grasp.cc ch6_devices.cc
  ch6_fixtures.cc cohort.cc device_noise.cc emulator_sources.cc generic_ch4_exp1.cc
  generic_reach.cc motion.cc registration_pairs.cc registry.cc scene_session.cc)
set(_deps "")
foreach(m ${PBDVR_MODULES})
  if(m STREQUAL "synth")
    break()
  endif()
  if(TARGET pbdvr_${m})
    list(APPEND _deps pbdvr_${m})
  endif()
endforeach()
pbdvr_add_library(synth SOURCES ${_synth_sources} DEPS ${_deps})
