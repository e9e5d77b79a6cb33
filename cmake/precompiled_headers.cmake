# Precompiled headers (option PBDVR_PRECOMPILED_HEADERS): the standard, Eigen, nlohmann/json and
# fmt headers (and GoogleTest's in tests) that nearly every unity batch parses again, parsed
# once per set of compile flags. A clean build of 55 batches spent about 320 s of its ~1,200 s
# of CPU parsing headers (measured with -fsyntax-only on each batch's #include lines).
#
# A precompiled header is only valid for the flags it was made with (-fPIC, -O, the sanitizers),
# so there is one per flag set, each in a host object library that has exactly those flags:
#   pbdvr_pch_lib      module libraries and the pbdvr program (Debian's default -fPIE)
#   pbdvr_pch_lib_pic  module libraries the Python module links (-fPIC, python/CMakeLists.txt)
#   pbdvr_pch_test     GoogleTest executables (pbdvr_add_test's -O1 and GoogleTest's defines)
# Every other target (the Python module, the benchmarks, the fuzz-instrumented libraries)
# parses its headers as before. The headers are force-included first in every file of a
# target that uses them: no pbdvr source defines a macro those headers read.

set(PBDVR_PCH_HEADERS
    <algorithm> <array> <atomic> <chrono> <cmath> <cstdint> <cstring> <filesystem> <fstream>
    <functional> <limits> <map> <memory> <mutex> <optional> <set> <sstream> <string>
    <string_view> <thread> <utility> <vector>
    <Eigen/Core> <Eigen/Geometry> <fmt/format.h> <nlohmann/json.hpp>)

function(_pbdvr_pch_host name)
  cmake_parse_arguments(ARG "PIC;TEST" "" "" ${ARGN})
  set(source ${PROJECT_BINARY_DIR}/generated/${name}.cc)
  file(CONFIGURE OUTPUT ${source} CONTENT "// host of the precompiled header ${name}\n")
  add_library(${name} OBJECT ${source})
  set_target_properties(${name} PROPERTIES UNITY_BUILD OFF POSITION_INDEPENDENT_CODE ${ARG_PIC})
  # The same usage requirements as the consumers (fmt's and toml++'s header-only definitions).
  target_link_libraries(${name} PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json pbdvr::fmt
                                        pbdvr::toml)
  set(headers ${PBDVR_PCH_HEADERS})
  if(ARG_TEST)
    target_link_libraries(${name} PRIVATE GTest::gtest)
    pbdvr_test_compile_options(${name})
    list(APPEND headers <gtest/gtest.h>)
  endif()
  target_precompile_headers(${name} PRIVATE ${headers})
endfunction()

# A host is made only when some target uses it.
function(_pbdvr_reuse_pch target host)
  if(NOT TARGET ${host})
    _pbdvr_pch_host(${host} ${ARGN})
  endif()
  target_precompile_headers(${target} REUSE_FROM ${host})
endfunction()

# Called once, after every target is defined (top-level CMakeLists.txt).
function(pbdvr_use_precompiled_headers)
  get_property(libraries GLOBAL PROPERTY PBDVR_LIBRARY_TARGETS)
  foreach(t ${libraries} pbdvr)
    if(NOT TARGET ${t})
      continue()
    endif()
    get_target_property(own_options ${t} COMPILE_OPTIONS)
    if(own_options MATCHES "fuzzer-no-link")  # the fuzz builds' coverage-instrumented libraries
      continue()
    endif()
    get_target_property(pic ${t} POSITION_INDEPENDENT_CODE)
    if(pic)
      _pbdvr_reuse_pch(${t} pbdvr_pch_lib_pic PIC)
    else()
      _pbdvr_reuse_pch(${t} pbdvr_pch_lib)
    endif()
  endforeach()
  get_property(tests GLOBAL PROPERTY PBDVR_TEST_TARGETS)
  foreach(t ${tests})
    _pbdvr_reuse_pch(${t} pbdvr_pch_test TEST)
  endforeach()
endfunction()
