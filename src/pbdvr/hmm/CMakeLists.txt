# Hidden Markov models (thesis section 4.3.2.2 and appendix B): Gaussian-mixture and discrete
# multi-stream emissions, scaled forward/backward, multi-sequence Baum-Welch, Viterbi, JSON I/O.
set(_hmm_sources
  inference.cc init.cc model.cc model_io.cc sample.cc sequences_io.cc train.cc)
pbdvr_add_library(hmm SOURCES ${_hmm_sources} DEPS pbdvr_core pbdvr_signal)
