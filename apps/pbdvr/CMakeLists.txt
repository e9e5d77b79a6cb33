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
# The top-level commands each group defines: main.cc builds only the groups of the command a
# command line runs (building all 170 commands took half of pbdvr's start-up), and checks this
# table against what the groups define whenever it builds them all (`pbdvr --help`).
set(PBDVR_COMMANDS_bridge robot-server execute)
set(PBDVR_COMMANDS_calibrate_glove calibrate)
set(PBDVR_COMMANDS_calibrate_registration calibrate)
set(PBDVR_COMMANDS_capture capture)
set(PBDVR_COMMANDS_emulate emulate)
set(PBDVR_COMMANDS_export export)
set(PBDVR_COMMANDS_fixtures fixtures)
set(PBDVR_COMMANDS_grasp grasp)
set(PBDVR_COMMANDS_hmm hmm)
set(PBDVR_COMMANDS_learn demos cluster learn)
set(PBDVR_COMMANDS_mobile mobile)
set(PBDVR_COMMANDS_models robot-model)
set(PBDVR_COMMANDS_nurbs nurbs trajectory)
set(PBDVR_COMMANDS_report report)
set(PBDVR_COMMANDS_robot simulate)
set(PBDVR_COMMANDS_run run)
set(PBDVR_COMMANDS_session info validate import)
set(PBDVR_COMMANDS_synth synth)
set(PBDVR_COMMANDS_tasks grasping tasks)
set(PBDVR_COMMANDS_view view)
set(PBDVR_COMMANDS_workflow workflow)
set(PBDVR_COMMANDS_workflow_tables workflow)
set(_groups "")
set(_kept "")
foreach(f ${PBDVR_CMD_SOURCES})
  get_filename_component(n ${f} NAME_WE)
  string(REGEX REPLACE "^cmd_" "" g ${n})
  if(PBDVR_ONLY_COMMANDS AND NOT g IN_LIST PBDVR_ONLY_COMMANDS)
    continue()
  endif()
  if(NOT DEFINED PBDVR_COMMANDS_${g})
    message(FATAL_ERROR "apps/pbdvr/CMakeLists.txt: no PBDVR_COMMANDS_${g} for ${f}")
  endif()
  list(APPEND _kept ${f})
  string(APPEND _groups "PBDVR_GROUP(${g}, \"${PBDVR_COMMANDS_${g}}\")\n")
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
                                    nlohmann_json::nlohmann_json pbdvr::fmt Threads::Threads)
target_compile_definitions(pbdvr PRIVATE PBDVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Its own copy of the C++ runtime: loading and relocating libstdc++.so took 1.1 ms of every
# command's 7 (a learn of ch4-exp4 takes 25). The plugins keep the shared one: they exchange
# only standard containers with pbdvr (same layout, both allocating with malloc) and no
# exception crosses (core/plugin.h). Not under the sanitizers, which replace operator new.
if(NOT PBDVR_SANITIZE AND NOT PBDVR_BUILD_FUZZERS)
  target_link_options(pbdvr PRIVATE -static-libstdc++ -static-libgcc)
endif()
