#include "engine/pictures/png.h"

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <vector>

namespace evacsim::engine {

std::string EncodePng(const cv::Mat& image) {
  std::vector<uchar> bytes;
  bool ok = false;
  std::string why = "cv::imencode failed";
  try {
    // zlib's default level: for a map picture about 40 % smaller than
    // OpenCV's default (level 1), in a tenth of a second.
    ok = !image.empty() && cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, 6});
  } catch (const cv::Exception& e) {
    why = e.err;
  }
  if (!ok) {
    throw std::runtime_error("cannot encode a " + std::to_string(image.cols) + "x" +
                             std::to_string(image.rows) + " picture as PNG: " + why);
  }
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace evacsim::engine
