# Unit tests of the synthetic-data module: device and motion models, generators.
set(_synth_tests
  ch3_seeds_test.cc
  cohort_test.cc
  device_noise_test.cc
  generators_test.cc
  motion_test.cc
  scene_session_test.cc)
pbdvr_add_test(synth_test SOURCES ${_synth_tests} DEPS pbdvr_synth)
# The ch3 experiments over 100 seeds (minutes of virtual grasping): label slow.
pbdvr_add_test(synth_slow_test SOURCES ch3_seeds_slow_test.cc DEPS pbdvr_synth LABELS slow)
