# Google Benchmark binaries, one per <topic>_bench.cc, in build/bench/. Never run by ctest:
# speed is measured, not asserted.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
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
