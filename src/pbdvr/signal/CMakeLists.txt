# Signal processing for trajectory learning (thesis section 4.3): distance filtering,
# equalization, STFT (Eigen's FFT module, header-only) and k-means vector quantization
# (kmeans.h, own code).
set(_signal_sources
  distance_filter.cc equalize.cc kmeans.cc spectral_symbols.cc stft.cc vq.cc)
pbdvr_add_library(signal SOURCES ${_signal_sources} DEPS pbdvr_core)
