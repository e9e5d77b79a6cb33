#pragma once
// The OpenCV plugin's interface (pbdvr/core/plugin.h): cv::dft in libpbdvr_opencv.so, so that
// only processes that compute spectra load OpenCV and its libraries (TBB, LAPACK, X11: 20).

#include <string>

namespace pbdvr::signal {

struct OpencvApi {
  static constexpr const char* kName = "opencv";
  static constexpr int kAbi = 1;
  // cv::dft(DFT_ROWS | DFT_COMPLEX_OUTPUT) of a rows x cols row-major matrix into rows x cols
  // complex values (re, im interleaved, row-major); false and OpenCV's message on failure.
  bool (*dft_rows)(const double* input, int rows, int cols, double* output,
                   std::string* error) = nullptr;
};

}  // namespace pbdvr::signal
