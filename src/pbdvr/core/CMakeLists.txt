pbdvr_add_library(core
  SOURCES atomic_file.cc csv.cc error.cc json.cc memory.cc options.cc parallel.cc plugin.cc progress.cc
          random.cc
  DEPS Eigen3::Eigen pbdvr::fmt nlohmann_json::nlohmann_json pbdvr::toml Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(pbdvr_core PUBLIC ${PROJECT_BINARY_DIR}/generated)
