# Grasp analysis (thesis chapter 5): taxonomy, classifier with contact heuristics, evaluation,
# Barrett grasp mapping, postures from sessions, pregrasp planning.
pbdvr_add_library(grasp
  SOURCES taxonomy.cc taxonomy_file.cc glove_plausibility.cc postures.cc heuristics.cc
          classifier.cc evaluation.cc barrett.cc
          session_postures.cc pregrasp.cc experiment.cc
  DEPS pbdvr_core pbdvr_session pbdvr_nurbs pbdvr_traj)
