pbdvr_add_library(devices
  SOURCES serial_port.cc pty_link.cc cyberglove_protocol.cc cyberglove_driver.cc
          fastrak_protocol.cc fastrak_driver.cc emulator.cc
  DEPS pbdvr_core Eigen3::Eigen pbdvr::fmt Threads::Threads)
