# Every dependency is a Debian 12 package; scripts/install-deps.sh installs them all.
# pbdvr_require(<find_package args> DEBIAN <pkg>) fails with the package to install.
macro(pbdvr_require name)
  cmake_parse_arguments(_req "" "DEBIAN" "" ${ARGN})
  find_package(${name} ${_req_UNPARSED_ARGUMENTS} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "pbdvr: missing dependency ${name}: install the Debian package "
                        "'${_req_DEBIAN}' (or run scripts/install-deps.sh)")
  endif()
endmacro()

pbdvr_require(Eigen3 3.3 NO_MODULE DEBIAN libeigen3-dev)
pbdvr_require(SQLite3 DEBIAN libsqlite3-dev)
pbdvr_require(CLI11 CONFIG DEBIAN libcli11-dev)
pbdvr_require(tomlplusplus DEBIAN libtomlplusplus-dev)
pbdvr_require(nlohmann_json DEBIAN nlohmann-json3-dev)
pbdvr_require(fmt DEBIAN libfmt-dev)
pbdvr_require(Ceres DEBIAN libceres-dev)
pbdvr_require(OpenCV COMPONENTS core DEBIAN libopencv-dev)
pbdvr_require(NLopt DEBIAN libnlopt-cxx-dev)
pbdvr_require(ompl DEBIAN libompl-dev)
pbdvr_require(fcl DEBIAN libfcl-dev)
pbdvr_require(urdfdom DEBIAN liburdfdom-dev)
pbdvr_require(Boost 1.74 DEBIAN libboost-dev)
pbdvr_require(Threads DEBIAN libc6-dev)
if(PBDVR_BUILD_TESTS)
  pbdvr_require(GTest DEBIAN libgtest-dev)
endif()
if(PBDVR_BUILD_BENCHMARKS)
  pbdvr_require(benchmark DEBIAN libbenchmark-dev)
endif()

# CHOLMOD ships no CMake config on Debian 12: find it by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
if(NOT CHOLMOD_INCLUDE_DIR OR NOT CHOLMOD_LIBRARY)
  message(FATAL_ERROR "pbdvr: missing dependency CHOLMOD: install the Debian package "
                      "'libsuitesparse-dev' (or run scripts/install-deps.sh)")
endif()
add_library(pbdvr_cholmod INTERFACE)
target_include_directories(pbdvr_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(pbdvr_cholmod INTERFACE ${CHOLMOD_LIBRARY})
add_library(pbdvr::cholmod ALIAS pbdvr_cholmod)

add_library(pbdvr_ompl INTERFACE)
target_include_directories(pbdvr_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(pbdvr_ompl INTERFACE ${OMPL_LIBRARIES})
add_library(pbdvr::ompl ALIAS pbdvr_ompl)

# toml++ header-only: the three files that read TOML compile its implementation, and no pbdvr
# process loads libtomlplusplus.so (1 ms of every start on the 2-core machine).
add_library(pbdvr_toml INTERFACE)
target_compile_definitions(pbdvr_toml INTERFACE TOML_HEADER_ONLY=1)
add_library(pbdvr::toml ALIAS pbdvr_toml)

# fmt header-only too: no pbdvr process loads libfmt.so, which would bring the shared libstdc++
# back into pbdvr, linked with its own copy (apps/pbdvr/CMakeLists.txt).
add_library(pbdvr_fmt INTERFACE)
target_link_libraries(pbdvr_fmt INTERFACE fmt::fmt-header-only)
add_library(pbdvr::fmt ALIAS pbdvr_fmt)

add_library(pbdvr_opencv INTERFACE)
target_include_directories(pbdvr_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pbdvr_opencv INTERFACE ${OpenCV_LIBS})
add_library(pbdvr::opencv ALIAS pbdvr_opencv)

add_library(pbdvr_urdfdom INTERFACE)
target_include_directories(pbdvr_urdfdom SYSTEM INTERFACE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(pbdvr_urdfdom INTERFACE ${urdfdom_LIBRARIES})
add_library(pbdvr::urdfdom ALIAS pbdvr_urdfdom)

# Compression and checksums of the MCAP export (module export): zstd and lz4 chunks, CRC-32.
pbdvr_require(ZLIB DEBIAN zlib1g-dev)
find_package(PkgConfig REQUIRED)
pkg_check_modules(zstd IMPORTED_TARGET libzstd)
pkg_check_modules(lz4 IMPORTED_TARGET liblz4)
if(NOT zstd_FOUND OR NOT lz4_FOUND)
  message(FATAL_ERROR "pbdvr: missing dependency zstd or lz4: install the Debian packages "
                      "'libzstd-dev liblz4-dev' (or run scripts/install-deps.sh)")
endif()

# SQLite and the MCAP export's compressors are linked from their static archives into
# executables (the pbdvr binary, the tests): loading each shared library cost 0.1-0.45 ms of
# every pbdvr start on the 2-core machine. Shared objects (the Python module, the plugins) keep
# the shared libraries, for which Debian's archives are not built; so do the sanitizer builds.
function(pbdvr_static_in_executables alias target archive)
  find_library(PBDVR_STATIC_${alias} NAMES ${archive})
  add_library(pbdvr_${alias} INTERFACE)
  if(PBDVR_STATIC_${alias} AND NOT PBDVR_SANITIZE)
    target_link_libraries(pbdvr_${alias} INTERFACE
      "$<IF:$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>,${PBDVR_STATIC_${alias}},${target}>")
  else()
    target_link_libraries(pbdvr_${alias} INTERFACE ${target})
  endif()
  add_library(pbdvr::${alias} ALIAS pbdvr_${alias})
endfunction()
pbdvr_static_in_executables(sqlite3 SQLite::SQLite3 libsqlite3.a)
pbdvr_static_in_executables(zstd PkgConfig::zstd libzstd.a)
pbdvr_static_in_executables(lz4 PkgConfig::lz4 liblz4.a)
pbdvr_static_in_executables(zlib ZLIB::ZLIB libz.a)
