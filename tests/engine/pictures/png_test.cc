#include "engine/pictures/png.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/pictures/canvas.h"

namespace evacsim::engine {
namespace {

std::uint32_t BigEndian32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) |
         (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

// A deterministic pattern that distinguishes x, y and channel.
cv::Mat Pattern(int w, int h) {
  cv::Mat image = MakeCanvas(w, h);
  std::uint32_t state = 12345;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      state = state * 1664525u + 1013904223u;
      image.at<cv::Vec3b>(y, x) =
          cv::Vec3b(std::uint8_t(x * 7 + y), std::uint8_t(state >> 24), std::uint8_t(y * 3));
    }
  }
  return image;
}

TEST(EncodePng, SignatureAndAnRgbHeader) {
  const std::string png = EncodePng(MakeCanvas(7, 5, {1, 2, 3}));
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(BigEndian32(png, 16), 7u);
  EXPECT_EQ(BigEndian32(png, 20), 5u);
  EXPECT_EQ(png[24], 8);  // bit depth
  EXPECT_EQ(png[25], 2);  // colour type: RGB
  EXPECT_EQ(png.substr(png.size() - 8, 4), "IEND");
}

TEST(EncodePng, DecodesBackToTheExactPixels) {
  for (const auto& [w, h] : {std::pair{1, 1}, std::pair{7, 5}, std::pair{3, 40}, std::pair{64, 1},
                             std::pair{800, 600}}) {
    const cv::Mat image = Pattern(w, h);
    const std::string png = EncodePng(image);
    const cv::Mat decoded =
        cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(decoded.type(), CV_8UC3) << w << "x" << h;
    ASSERT_EQ(decoded.size(), image.size()) << w << "x" << h;
    EXPECT_EQ(cv::norm(decoded, image, cv::NORM_INF), 0.0) << w << "x" << h;
  }
  // The colour reads back as drawn: RGB in the file, BGR in OpenCV.
  const std::string png = EncodePng(MakeCanvas(2, 2, {200, 100, 50}));
  const cv::Mat decoded =
      cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_COLOR);
  EXPECT_EQ(ColorAt(decoded, 1, 1), (Rgb{200, 100, 50}));
}

TEST(EncodePng, RefusesAnEmptyImage) {
  EXPECT_THROW(EncodePng(cv::Mat()), std::runtime_error);
}

}  // namespace
}  // namespace evacsim::engine
