pbdvr_add_test(devices_test
  SOURCES cyberglove_protocol_test.cc fastrak_protocol_test.cc driver_emulator_test.cc
  DEPS pbdvr_devices)
