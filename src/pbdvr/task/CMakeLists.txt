# Task recognition from grasp/release events, basic-task decomposition (table 3.1), programs.
pbdvr_add_library(task SOURCES recognition.cc program.cc demonstration.cc
  DEPS pbdvr_core pbdvr_session pbdvr_hand pbdvr_scene)
