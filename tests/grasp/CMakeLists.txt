pbdvr_add_test(grasp_test
  SOURCES barrett_test.cc classifier_test.cc evaluation_test.cc heuristics_test.cc postures_test.cc
          taxonomy_test.cc
  DEPS pbdvr_grasp)
# The synthetic data set and experiment 5.3.2 (needs the synth module).
pbdvr_add_test(grasp_synth_test SOURCES ch5_data_test.cc DEPS pbdvr_synth pbdvr_grasp)
