// PNG output for the pictures: the bytes of a file that the caller writes
// with WriteFileAtomically, once everything of a run is drawn.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace evacsim::engine {

// The PNG file of a canvas (canvas.h: 8-bit BGR), 8-bit RGB, by
// cv::imencode. Throws std::runtime_error if OpenCV cannot encode it.
std::string EncodePng(const cv::Mat& image);

}  // namespace evacsim::engine
