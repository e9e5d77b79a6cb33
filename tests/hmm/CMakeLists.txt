pbdvr_add_test(hmm_test
  SOURCES inference_test.cc train_test.cc model_io_test.cc
  DEPS pbdvr_hmm)
