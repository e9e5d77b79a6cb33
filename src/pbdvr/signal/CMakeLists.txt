# Signal processing for trajectory learning (thesis section 4.3): distance filtering,
# equalization, STFT (OpenCV cv::dft) and k-means vector quantization (kmeans.h, own code).
# OpenCV stays private: no public header includes it.
set(_signal_sources
  distance_filter.cc equalize.cc kmeans.cc spectral_symbols.cc stft.cc vq.cc)
pbdvr_add_library(signal SOURCES ${_signal_sources} DEPS pbdvr_core)
target_link_libraries(pbdvr_signal PRIVATE pbdvr::opencv)
