# The CLI is thin: every cmd_<group>.cc defines pbdvr::cli::AddCommands_<group>(app, ctx); the
# table of groups is generated from the file names below, so adding a command group is adding
# a file and its name here (scripts/check_sources_listed.py catches a file left out).
set(PBDVR_CMD_SOURCES
  cmd_bridge.cc
  cmd_calibrate_glove.cc
  cmd_calibrate_registration.cc
  cmd_capture.cc
  cmd_emulate.cc
  cmd_export.cc
  cmd_fixtures.cc
  cmd_grasp.cc
  cmd_hmm.cc
  cmd_learn.cc
  cmd_mobile.cc
  cmd_models.cc
  cmd_nurbs.cc
  cmd_report.cc
  cmd_robot.cc
  cmd_run.cc
  cmd_session.cc
  cmd_synth.cc
  cmd_tasks.cc
  cmd_view.cc
  cmd_workflow.cc
  cmd_workflow_tables.cc)
set(_groups "")
set(_kept "")
foreach(f ${PBDVR_CMD_SOURCES})
  get_filename_component(n ${f} NAME_WE)
  string(REGEX REPLACE "^cmd_" "" g ${n})
  if(PBDVR_ONLY_COMMANDS AND NOT g IN_LIST PBDVR_ONLY_COMMANDS)
    continue()
  endif()
  list(APPEND _kept ${f})
  string(APPEND _groups "PBDVR_GROUP(${g})\n")
endforeach()
set(PBDVR_CMD_SOURCES ${_kept})
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/generated/pbdvr_command_groups.inc CONTENT "${_groups}")

add_executable(pbdvr main.cc cli_options.cc cli_inputs.cc cli_programs.cc cli_robots.cc ${PBDVR_CMD_SOURCES})
target_include_directories(pbdvr PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
set(_module_targets "")
foreach(m ${PBDVR_MODULES})
  if(TARGET pbdvr_${m})
    list(APPEND _module_targets pbdvr_${m})
  endif()
endforeach()
target_link_libraries(pbdvr PRIVATE ${_module_targets} CLI11::CLI11 pbdvr::toml
                                    nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
target_compile_definitions(pbdvr PRIVATE PBDVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
