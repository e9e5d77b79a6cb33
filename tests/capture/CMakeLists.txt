pbdvr_add_test(capture_test
  SOURCES glove_calibration_test.cc capture_test.cc
  DEPS pbdvr_capture pbdvr_devices pbdvr_session)
pbdvr_add_test(capture_rates_test SOURCES capture_rates_test.cc
  DEPS pbdvr_capture pbdvr_devices pbdvr_session LABELS slow)
