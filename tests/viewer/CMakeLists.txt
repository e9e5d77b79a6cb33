# Unit tests of the viewer module: scene document invariants against the hand, grasping and
# robot modules, and the server's security rules over plain HTTP on 127.0.0.1 (in-process).
# The browser tests of the page live in browser/ (headless chromium, label viewer).
pbdvr_add_test(viewer_test SOURCES scene_document_test.cc server_test.cc live_test.cc
  DEPS pbdvr_viewer pbdvr_nurbs pbdvr_robot pbdvr_task)
# The tests make their data with `pbdvr synth` and check files with `pbdvr nurbs info`.
pbdvr_add_test_binary_dependency(viewer_test)
if(TARGET viewer_test)
  # live_test.cc talks to the live WebSocket with Beast's client.
  target_link_libraries(viewer_test PRIVATE Boost::headers)
endif()
add_subdirectory(browser)
