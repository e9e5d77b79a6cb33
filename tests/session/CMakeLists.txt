pbdvr_add_test(session_test
  SOURCES session_roundtrip_test.cc demos_test.cc validate_test.cc array_import_test.cc
          inputs_test.cc positions_test.cc library_errors_test.cc
  DEPS pbdvr_session pbdvr::sqlite3 PkgConfig::PBDVR_MATIO PkgConfig::PBDVR_LIBZIP)
