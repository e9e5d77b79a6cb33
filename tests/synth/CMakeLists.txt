# Unit tests of the synthetic-data module: device and motion models, generators.
file(GLOB _synth_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(FILTER _synth_tests EXCLUDE REGEX "_slow_test\\.cc$")
pbdvr_add_test(synth_test SOURCES ${_synth_tests} DEPS pbdvr_synth)
# The ch3 experiments over 100 seeds (minutes of virtual grasping): label slow.
pbdvr_add_test(synth_slow_test SOURCES ch3_seeds_slow_test.cc DEPS pbdvr_synth LABELS slow)
