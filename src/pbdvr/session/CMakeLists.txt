# MATLAB (.mat v5/v7/v7.3) and NumPy .npz readers: Debian's libmatio-dev and libzip-dev, in the
# arrays plugin (libpbdvr_arrays.so: libmatio alone brings 35 shared libraries).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PBDVR_MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)
pkg_check_modules(PBDVR_LIBZIP REQUIRED IMPORTED_TARGET GLOBAL libzip)
pbdvr_add_library(session
  SOURCES array_import.cc demos.cc inputs.cc inspect.cc plain_text.cc positions.cc session.cc
          sqlite_db.cc
  DEPS pbdvr_core pbdvr::sqlite3 nlohmann_json::nlohmann_json)
pbdvr_add_plugin(arrays FOR session SOURCES arrays_plugin.cc
  LIBS PkgConfig::PBDVR_MATIO PkgConfig::PBDVR_LIBZIP)
