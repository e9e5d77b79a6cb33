# Signal processing for trajectory learning (thesis section 4.3): distance filtering,
# equalization, STFT (OpenCV cv::dft) and k-means vector quantization (kmeans.h, own code).
# OpenCV stays private: no public header includes it.
file(GLOB _signal_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
pbdvr_add_library(signal SOURCES ${_signal_sources} DEPS pbdvr_core)
target_link_libraries(pbdvr_signal PRIVATE pbdvr::opencv)
