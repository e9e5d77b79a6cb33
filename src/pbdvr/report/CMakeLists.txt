# The report sits on top of every module: it runs the thesis experiments end to end.
set(PBDVR_REPORT_CHAPTERS
  ch3_assembly.cc ch3_mobile.cc ch4_learning.cc ch4_nurbs.cc ch5_grasp.cc ch6_fixtures.cc
  ch_simulation.cc)
set(_deps "")
foreach(m ${PBDVR_MODULES})
  if(TARGET pbdvr_${m} AND NOT m STREQUAL "report")
    list(APPEND _deps pbdvr_${m})
  endif()
endforeach()
pbdvr_add_library(report
  SOURCES common.cc experiments.cc table.cc study_tables.cc thesis_report.cc chapters.cc ${PBDVR_REPORT_CHAPTERS}
  DEPS ${_deps} pbdvr_core)
target_compile_definitions(pbdvr_report PRIVATE PBDVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
