# pbdvr_add_library(<module> SOURCES a.cc ... DEPS <targets>)
#   defines the static library pbdvr_<module> (alias pbdvr::<module>) from sources in
#   src/pbdvr/<module>/; headers live beside them and are included as "pbdvr/<module>/x.h".
function(pbdvr_add_library module)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(pbdvr_${module} STATIC ${ARG_SOURCES})
  add_library(pbdvr::${module} ALIAS pbdvr_${module})
  target_include_directories(pbdvr_${module} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(pbdvr_${module} PUBLIC ${ARG_DEPS})
  target_compile_features(pbdvr_${module} PUBLIC cxx_std_20)
  set_property(GLOBAL APPEND PROPERTY PBDVR_LIBRARY_TARGETS pbdvr_${module})
endfunction()

# pbdvr_add_plugin(<name> FOR <module> SOURCES a.cc ... LIBS <targets>)
#   the shared module libpbdvr_<name>.so (pbdvr/core/plugin.h) in PBDVR_PLUGIN_OUTPUT_DIR, which
#   links LIBS (the dependency it keeps out of every other process) and no pbdvr library.
#   Building pbdvr_<module>, which loads it, builds it.
function(pbdvr_add_plugin name)
  cmake_parse_arguments(ARG "" "FOR" "SOURCES;LIBS" ${ARGN})
  add_library(pbdvr_plugin_${name} MODULE ${ARG_SOURCES})
  set_target_properties(pbdvr_plugin_${name} PROPERTIES
    OUTPUT_NAME pbdvr_${name}
    LIBRARY_OUTPUT_DIRECTORY ${PBDVR_PLUGIN_OUTPUT_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    UNITY_BUILD OFF)
  target_include_directories(pbdvr_plugin_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(pbdvr_plugin_${name} PRIVATE ${ARG_LIBS})
  target_compile_features(pbdvr_plugin_${name} PRIVATE cxx_std_20)
  # Every symbol resolved at build time: a plugin missing one fails to link, not to load.
  # (Not under the sanitizers: their runtime is linked into the executable only.)
  if(NOT PBDVR_SANITIZE)
    target_link_options(pbdvr_plugin_${name} PRIVATE -Wl,--no-undefined)
  endif()
  add_dependencies(pbdvr_${ARG_FOR} pbdvr_plugin_${name})
  set_property(GLOBAL APPEND PROPERTY PBDVR_PLUGIN_TARGETS pbdvr_plugin_${name})
endfunction()

# The pbdvr binary the tests run (PBDVR_BINARY): this build's, or PBDVR_TEST_BINARY when given.
# The sanitizer build of the unit tests gives the Release build's, so it does not compile the
# command-line program only for the viewer tests to make their data with it.
set(PBDVR_TEST_BINARY "" CACHE FILEPATH "pbdvr binary the tests run (empty: this build's)")
if(PBDVR_TEST_BINARY)
  set(PBDVR_TEST_BINARY_PATH "${PBDVR_TEST_BINARY}")
else()
  set(PBDVR_TEST_BINARY_PATH "$<TARGET_FILE:pbdvr>")
endif()
# pbdvr_add_test_binary_dependency(<test>): <test> runs PBDVR_BINARY, so build it first.
function(pbdvr_add_test_binary_dependency name)
  if(TARGET ${name} AND NOT PBDVR_TEST_BINARY)
    add_dependencies(${name} pbdvr)
  endif()
endfunction()

# pbdvr_test_compile_options(<target>): the compile options of every GoogleTest executable (and
# of the host of their precompiled header, cmake/precompiled_headers.cmake, which must match).
function(pbdvr_test_compile_options name)
  # Tests set the options they vary by designated initializers ({.features = "all"}); GCC 12
  # warns about every field left to its default there.
  target_compile_options(${name} PRIVATE
    $<$<CXX_COMPILER_ID:GNU>:-Wno-missing-field-initializers>)
  # Test code itself at -O1 in the optimised builds: the libraries it checks keep their -O3,
  # and a test file's own code (set-ups, references, GoogleTest's macros) compiles in about 30%
  # less time (the capture CLI tests 40 s -> 28 s, robot_test 49 s -> 35 s of CPU, GCC 12). Without
  # -ffast-math or FMA flags every optimisation level rounds the same, so tests compute the
  # same numbers.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release,RelWithDebInfo,MinSizeRel>:-O1>)
endfunction()

# pbdvr_add_test(<name> SOURCES a_test.cc ... DEPS <targets>)
#   a GoogleTest executable registered with ctest (each TEST a ctest case). Label "unit".
#   Linked with pbdvr_testing (tests/testing: scratch folders, scene builders).
function(pbdvr_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT PBDVR_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} pbdvr_testing GTest::gtest GTest::gtest_main)
  pbdvr_test_compile_options(${name})
  set_property(GLOBAL APPEND PROPERTY PBDVR_TEST_TARGETS ${name})
  target_compile_definitions(${name} PRIVATE
    PBDVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PBDVR_BINARY="${PBDVR_TEST_BINARY_PATH}")
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
  # The sanitizer build compiles only the unit tests: `cmake --build B --target pbdvr_unit_tests`.
  if(NOT TARGET pbdvr_unit_tests)
    add_custom_target(pbdvr_unit_tests)
  endif()
  if("unit" IN_LIST labels OR "slow" IN_LIST labels)
    add_dependencies(pbdvr_unit_tests ${name})
  endif()
endfunction()

# pbdvr_add_bench(<name> SOURCES a_bench.cc ... DEPS <targets>): a Google Benchmark binary.
function(pbdvr_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT PBDVR_BUILD_BENCHMARKS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark benchmark::benchmark_main)
  # PBDVR_BINARY: the program, for benchmarks of whole commands (cli_bench.cc).
  target_compile_definitions(${name} PRIVATE PBDVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             PBDVR_BINARY="$<TARGET_FILE:pbdvr>")
  add_dependencies(${name} pbdvr)
  # The header-only builders of tests/testing (the bench and test set-ups are the same).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()
