# libFuzzer targets (clang only): the CSV importer and the session reader must never crash.
if(NOT PBDVR_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PBDVR_BUILD_FUZZERS needs clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()
# Coverage in the code under test (the CSV and session readers), not only in the targets' own
# files. The unit tests that link these libraries in the same build run unchanged: the
# sanitizer runtime has empty default coverage callbacks.
target_compile_options(pbdvr_core PRIVATE -fsanitize=fuzzer-no-link)
target_compile_options(pbdvr_session PRIVATE -fsanitize=fuzzer-no-link)
foreach(f fuzz_csv.cc fuzz_session.cc)
  get_filename_component(t ${f} NAME_WE)
  add_executable(${t} ${f})
  target_link_libraries(${t} PRIVATE pbdvr_session)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
