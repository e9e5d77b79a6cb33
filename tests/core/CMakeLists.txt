pbdvr_add_test(core_test SOURCES csv_test.cc options_test.cc atomic_file_test.cc random_test.cc
               parallel_test.cc plugin_test.cc regular_file_test.cc
               DEPS pbdvr_core)
if(TARGET core_test)
  # The plugin plugin_test.cc loads, in a folder of its own (not among pbdvr's plugins).
  add_library(core_test_plugin MODULE plugin_test_module.cc)
  set_target_properties(core_test_plugin PROPERTIES
    OUTPUT_NAME pbdvr_coretest
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins
    CXX_VISIBILITY_PRESET hidden)
  target_include_directories(core_test_plugin PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(core_test_plugin PRIVATE cxx_std_20)
  add_dependencies(core_test core_test_plugin)
  target_compile_definitions(core_test PRIVATE
    PBDVR_TEST_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugins")
endif()
