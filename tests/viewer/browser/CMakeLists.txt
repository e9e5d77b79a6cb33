# The viewer page in headless chromium (run.sh): exported and served pages of pbdvr's inputs,
# the editor's save through pbdvr's server, and the server's security rules.
if(PBDVR_BUILD_TESTS AND PBDVR_VIEWER)
  add_test(NAME viewer.browser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:pbdvr> ${PBDVR_VIEWER_DIR})
  # The longest single test (about 80 s): COST makes ctest -j start it first, not last.
  set_tests_properties(viewer.browser PROPERTIES LABELS viewer TIMEOUT 300 COST 1000)
endif()
