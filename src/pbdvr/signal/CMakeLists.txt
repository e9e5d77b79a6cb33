# Signal processing for trajectory learning (thesis section 4.3): distance filtering,
# equalization, STFT (OpenCV cv::dft) and k-means vector quantization (kmeans.h, own code).
# OpenCV loads only in processes that compute spectra: libpbdvr_opencv.so.
set(_signal_sources
  distance_filter.cc equalize.cc kmeans.cc spectral_symbols.cc stft.cc vq.cc)
pbdvr_add_library(signal SOURCES ${_signal_sources} DEPS pbdvr_core)
pbdvr_add_plugin(opencv FOR signal SOURCES opencv_plugin.cc LIBS pbdvr::opencv)
