file(GLOB _grasp_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
pbdvr_add_test(grasp_test SOURCES ${_grasp_tests} DEPS pbdvr_grasp)
