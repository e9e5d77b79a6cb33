pbdvr_add_test(export_test SOURCES cdr_test.cc mcap_writer_test.cc controller_programs_test.cc DEPS pbdvr_export pbdvr::zlib)
# Debian's interpreter (python3-yaml) when the top CMakeLists found it.
set(_pbdvr_py python3)
if(Python3_EXECUTABLE)
  set(_pbdvr_py ${Python3_EXECUTABLE})
endif()
if(PBDVR_BUILD_TESTS)
  # The MCAP files checked by an independent reader (Node.js @mcap/core + rosmsg2 CDR decoding,
  # Python sqlite3 for the session side); scripts/test.sh installs the reader with npm ci.
  add_test(NAME export.mcap_independent_reader
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap_test.sh $<TARGET_FILE:pbdvr>)
  set_tests_properties(export.mcap_independent_reader PROPERTIES LABELS cli TIMEOUT 300
                       ENVIRONMENT "PBDVR_PYTHON=${_pbdvr_py}")
endif()
if(PBDVR_BUILD_TESTS)
  add_test(NAME export.controller_programs
           COMMAND ${_pbdvr_py} ${CMAKE_CURRENT_SOURCE_DIR}/controller_test.py $<TARGET_FILE:pbdvr>)
  set_tests_properties(export.controller_programs PROPERTIES LABELS cli TIMEOUT 300)
endif()
