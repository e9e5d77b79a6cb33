# Grasp analysis (thesis chapter 5): taxonomy, classifier with contact heuristics, evaluation,
# Barrett grasp mapping, pregrasp planning.
pbdvr_add_library(grasp
  SOURCES taxonomy.cc postures.cc heuristics.cc classifier.cc evaluation.cc barrett.cc
  DEPS pbdvr_core)
