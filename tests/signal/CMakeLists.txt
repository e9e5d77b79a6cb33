pbdvr_add_test(signal_test
  SOURCES distance_filter_test.cc equalize_test.cc kmeans_test.cc stft_opencv_test.cc
          stft_test.cc vq_test.cc
  DEPS pbdvr_signal pbdvr::opencv)
