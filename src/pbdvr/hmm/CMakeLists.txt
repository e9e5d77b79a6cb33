# Hidden Markov models (thesis section 4.3.2.2 and appendix B): Gaussian-mixture and discrete
# multi-stream emissions, scaled forward/backward, multi-sequence Baum-Welch, Viterbi, JSON I/O.
file(GLOB _hmm_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
pbdvr_add_library(hmm SOURCES ${_hmm_sources} DEPS pbdvr_core pbdvr_signal)
