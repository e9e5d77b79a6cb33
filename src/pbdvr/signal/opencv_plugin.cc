// libpbdvr_opencv.so (pbdvr/signal/opencv_plugin_api.h): OpenCV's DFT for stft.cc.

#include <cstring>
#include <exception>

#include <opencv2/core.hpp>

#include "pbdvr/core/plugin.h"
#include "pbdvr/signal/opencv_plugin_api.h"

namespace pbdvr::signal {
namespace {

bool DftRows(const double* input, int rows, int cols, double* output, std::string* error) {
  try {
    const cv::Mat in(rows, cols, CV_64F, const_cast<double*>(input));
    cv::Mat spectrum;
    cv::dft(in, spectrum, cv::DFT_ROWS | cv::DFT_COMPLEX_OUTPUT);
    const size_t row_bytes = sizeof(double) * 2 * static_cast<size_t>(cols);
    for (int r = 0; r < rows; ++r) {
      std::memcpy(output + static_cast<size_t>(r) * 2 * cols, spectrum.ptr<double>(r), row_bytes);
    }
    return true;
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
}

const OpencvApi kApi{&DftRows};

}  // namespace
}  // namespace pbdvr::signal

PBDVR_PLUGIN_ENTRY(opencv, pbdvr::signal::OpencvApi, pbdvr::signal::kApi)
