pbdvr_add_library(session
  SOURCES demos.cc inputs.cc inspect.cc plain_text.cc positions.cc session.cc sqlite_db.cc
  DEPS pbdvr_core SQLite::SQLite3 nlohmann_json::nlohmann_json)
