pbdvr_add_test(bridge_test SOURCES server_test.cc DEPS pbdvr_bridge)
pbdvr_add_test(bridge_cli_test SOURCES execute_test.cc DEPS pbdvr_bridge LABELS cli)
pbdvr_add_test_binary_dependency(bridge_cli_test)
