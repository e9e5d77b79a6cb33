pbdvr_add_test(capture_test
  SOURCES glove_calibration_test.cc capture_test.cc capture_faults_test.cc capture_tap_test.cc
  DEPS pbdvr_capture pbdvr_devices pbdvr_session)
