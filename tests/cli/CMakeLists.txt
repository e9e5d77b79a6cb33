# End-to-end tests of the pbdvr binary, a <group>_test.cc per command group, label "cli".
set(_cli_tests
  array_import_test.cc
  capture_test.cc
  examples_test.cc
  fixtures_test.cc
  grasp_test.cc
  hmm_test.cc
  learn_test.cc
  mobile_test.cc
  models_test.cc
  nurbs_test.cc
  plugins_test.cc
  realdata_test.cc
  robot_test.cc
  session_test.cc
  synth_test.cc
  tasks_test.cc
  taxonomy_test.cc
  threads_test.cc
  view_test.cc
  workflow_test.cc)
# One executable for every group: the groups share GoogleTest's headers and cli_util, which
# twenty executables each compiled and linked again. PBDVR_ONLY_COMMANDS keeps the groups of
# the commands it names.
set(_cli_sources cli_util.cc)
foreach(f ${_cli_tests})
  get_filename_component(n ${f} NAME_WE)
  string(REGEX REPLACE "_test$" "" g ${n})
  if(PBDVR_ONLY_COMMANDS AND NOT g IN_LIST PBDVR_ONLY_COMMANDS)
    continue()
  endif()
  list(APPEND _cli_sources ${f})
endforeach()
list(LENGTH _cli_sources _cli_count)
if(_cli_count GREATER 1)
  pbdvr_add_test(cli_test SOURCES ${_cli_sources} DEPS pbdvr_core LABELS cli)
  pbdvr_add_test_binary_dependency(cli_test)
  if(TARGET cli_test)
    target_include_directories(cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    # The live view test talks to `capture --view`'s WebSocket with Beast's client.
    target_link_libraries(cli_test PRIVATE Boost::headers)
    # Two even unity batches rather than 16 + 4 files: neither is left alone on one core at the
    # end of the build.
    set_target_properties(cli_test PROPERTIES UNITY_BUILD_BATCH_SIZE 10)
  endif()
endif()
