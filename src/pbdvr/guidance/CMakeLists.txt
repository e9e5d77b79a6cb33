# Virtual fixtures (guidance) of thesis chapter 6: peg-in-hole trials and their evaluation.
# Named for what it does, not "fixtures", which reads as test fixtures; the CLI keeps
# `pbdvr fixtures`.
pbdvr_add_library(guidance
  SOURCES peg_in_hole.cc trials.cc analysis.cc fitts.cc session_trials.cc simulation.cc
          fixture_monitor.cc
  DEPS pbdvr_core pbdvr_session pbdvr_stats)
