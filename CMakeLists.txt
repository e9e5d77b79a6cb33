cmake_minimum_required(VERSION 3.25)
project(pbdvr VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(PBDVR_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PBDVR_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(PBDVR_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(PBDVR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# A clean build on 2 cores spends most of its time parsing the same heavy headers (Eigen,
# nlohmann/json, GoogleTest) once per file: compiling each target as batches of 16 files
# roughly halves it. Names at file scope (anonymous namespaces) must therefore be unique within
# a module (or a test binary). -DPBDVR_UNITY_BUILD=OFF for quicker rebuilds of one file.
# Precompiled standard, Eigen, JSON, fmt and GoogleTest headers (cmake/precompiled_headers.cmake).
option(PBDVR_PRECOMPILED_HEADERS "Parse the common heavy headers once per flag set" ON)
option(PBDVR_UNITY_BUILD "Compile each target in batches of 16 files (faster clean builds)" ON)
set(CMAKE_UNITY_BUILD ${PBDVR_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)

if(PBDVR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen assumes glibc's malloc is not aligned under ASan and then frees through its own
  # offset header; the uninstrumented Debian libraries (OMPL, Ceres, ...) were built assuming
  # it is, and template instantiations are shared between them and our code, so memory
  # allocated on one side was freed on the other (ASan: bad-free in OMPL's ProjectionMatrix).
  # glibc and ASan both return 16-byte-aligned blocks on x86-64: say so, as those builds did.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(PBDVR_BUILD_FUZZERS AND NOT PBDVR_SANITIZE)
  # Sanitizers in every library a fuzz target links; the coverage libFuzzer steers by is added
  # to the fuzzed libraries only (tests/fuzz/CMakeLists.txt), so the fuzz targets can also be
  # built in the sanitizer build of the unit tests (scripts/test.sh does).
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(PBDVR_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # A batch #includes its .cc files, so GCC takes a class of one file that holds a type from that
  # file's anonymous namespace (a pimpl's helper) for a header class leaking it: not so here.
  add_compile_options(-Wno-subobject-linkage)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 at -O3 reports a memcpy overlap inside std::string's operator+ ("accessing
  # 9223372036854775810 or more bytes"), a false positive of GCC 12 in C++20 mode that many
  # projects hit (its libstdc++ cannot show the prepend to a temporary does not overlap).
  add_compile_options(-Wno-restrict)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(deps)
include(pbdvr)
if(PBDVR_BUILD_TESTS)
  include(GoogleTest)
  enable_testing()
endif()

configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/generated/pbdvr/version.h @ONLY)
# Plugins (pbdvr/core/plugin.h): libpbdvr_<name>.so, in lib/pbdvr beside bin/ as the loader looks.
set(PBDVR_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/pbdvr)
configure_file(cmake/build_paths.h.in ${PROJECT_BINARY_DIR}/generated/pbdvr/build_paths.h @ONLY)

# Modules, bottom-up (DESIGN.md). A module may use only those listed before it; the
# dependency edges themselves are declared in each module's CMakeLists.txt.
set(PBDVR_MODULES core session devices capture signal hmm nurbs traj hand scene task robot
                  grasp stats guidance export bridge viewer synth report)
# Development aid: -DPBDVR_ONLY="core;session" builds just those modules, and
# -DPBDVR_ONLY_COMMANDS="session;run" just those CLI groups (and their CLI tests).
set(PBDVR_ONLY "" CACHE STRING "Build only these modules (empty: all)")
set(PBDVR_ONLY_COMMANDS "" CACHE STRING "Build only these CLI command groups (empty: all)")
if(PBDVR_ONLY)
  set(PBDVR_MODULES ${PBDVR_ONLY})
endif()
foreach(m ${PBDVR_MODULES})
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/pbdvr/${m}/CMakeLists.txt)
    add_subdirectory(src/pbdvr/${m})
  endif()
endforeach()

add_subdirectory(apps/pbdvr)
# The browser viewer's bundle (needs node and npm; option PBDVR_VIEWER).
add_subdirectory(apps/viewer)

# Python bindings (python/README.md): on by default when Python's headers and pybind11 are found
# (not in the sanitizer and partial builds, which do not build every module).
# Debian's interpreter (python3-numpy, -pytest, -scipy), not a python3 earlier on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
set(_pbdvr_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND AND NOT PBDVR_ONLY AND NOT PBDVR_SANITIZE)
  set(_pbdvr_python_default ON)
endif()
option(PBDVR_PYTHON "Build the pbdvr Python module (python/)" ${_pbdvr_python_default})
if(PBDVR_PYTHON)
  add_subdirectory(python)
endif()

if(PBDVR_BUILD_TESTS OR PBDVR_BUILD_BENCHMARKS OR PBDVR_BUILD_FUZZERS)
  # tests/<module> for every module built, then the shared helpers, the CLI tests, the
  # benchmarks and the fuzz targets (tests/workflow is a script that scripts/test.sh runs).
  foreach(d testing ${PBDVR_MODULES} cli bench fuzz)
    if(EXISTS ${PROJECT_SOURCE_DIR}/tests/${d}/CMakeLists.txt)
      add_subdirectory(tests/${d})
    endif()
  endforeach()
endif()

# After every target exists: which precompiled header each one reuses depends on its flags.
if(PBDVR_PRECOMPILED_HEADERS)
  include(precompiled_headers)
  pbdvr_use_precompiled_headers()
endif()
