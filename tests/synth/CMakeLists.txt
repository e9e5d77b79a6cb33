# Unit tests of the synthetic-data module: device and motion models, generators.
file(GLOB _synth_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
pbdvr_add_test(synth_test SOURCES ${_synth_tests} DEPS pbdvr_synth)
