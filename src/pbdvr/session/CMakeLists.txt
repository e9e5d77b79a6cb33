pbdvr_add_library(session
  SOURCES session.cc sqlite_db.cc
  DEPS pbdvr_core SQLite::SQLite3)
