# Google Benchmark binaries, one per <topic>_bench.cc, in build/bench/. Never run by ctest:
# speed is measured, not asserted.
set(_benches
  capture_bench.cc
  cli_bench.cc
  core_bench.cc
  cluster_bench.cc
  guidance_bench.cc
  learn_bench.cc
  mobile_bench.cc
  nurbs_bench.cc
  nurbs_errbound_bench.cc
  robot_bench.cc
  signal_hmm_bench.cc
  simulate_bench.cc
  synth_bench.cc)
set(_all "")
foreach(m ${PBDVR_MODULES})
  if(TARGET pbdvr_${m})
    list(APPEND _all pbdvr_${m})
  endif()
endforeach()
foreach(f ${_benches})
  get_filename_component(n ${f} NAME_WE)
  pbdvr_add_bench(${n} SOURCES ${f} DEPS ${_all})
endforeach()
