# End-to-end tests of the pbdvr binary: one executable per <group>_test.cc, label "cli".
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
  realdata_test.cc
  robot_test.cc
  session_test.cc
  synth_test.cc
  tasks_test.cc
  taxonomy_test.cc
  threads_test.cc
  view_test.cc
  workflow_test.cc)
foreach(f ${_cli_tests})
  get_filename_component(n ${f} NAME_WE)
  string(REGEX REPLACE "_test$" "" g ${n})
  if(PBDVR_ONLY_COMMANDS AND NOT g IN_LIST PBDVR_ONLY_COMMANDS)
    continue()
  endif()
  pbdvr_add_test(cli_${n} SOURCES ${f} cli_util.cc DEPS pbdvr_core LABELS cli)
  pbdvr_add_test_binary_dependency(cli_${n})
  if(TARGET cli_${n})
    target_include_directories(cli_${n} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
endforeach()
if(TARGET cli_capture_test)
  # The live view test talks to `capture --view`'s WebSocket with Beast's client.
  target_link_libraries(cli_capture_test PRIVATE Boost::headers)
endif()
