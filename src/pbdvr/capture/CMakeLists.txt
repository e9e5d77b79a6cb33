pbdvr_add_library(capture
  SOURCES device_worker.cc capture.cc glove_calibration.cc
  DEPS pbdvr_core pbdvr_session pbdvr_devices Eigen3::Eigen pbdvr::fmt nlohmann_json::nlohmann_json
       Threads::Threads)
