// The box plot of `analyze`: where its median and box are drawn, and the
// samples it refuses.
#include "engine/pictures/box_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <vector>

namespace evacsim::engine {
namespace {

// The box of {1, 2, 3, 4, 5} on an axis to 5: the median line (red) at 3/5
// of the plot's height, the box's fill between the quartiles 2 and 4, white
// above the upper whisker's end.
TEST(BoxPlot, TheMedianAndTheBoxAreWhereTheValuesPutThem) {
  const std::string png = BoxPlotPng("t", "m", {"g"}, {{1, 2, 3, 4, 5}});
  const cv::Mat image =
      cv::imdecode(std::vector<unsigned char>(png.begin(), png.end()), cv::IMREAD_COLOR);
  ASSERT_EQ(image.cols, 640);
  ASSERT_EQ(image.rows, 480);
  const int plot_top = 50, plot_h = 480 - 50 - 60, x = 80 + (640 - 80 - 20) / 2;
  const auto y = [&](double v) { return int(std::lround(plot_top + plot_h * (1.0 - v / 5.0))); };
  const cv::Vec3b median = image.at<cv::Vec3b>(y(3.0), x + 10);
  EXPECT_GT(median[2], 150);  // red
  EXPECT_LT(median[0], 100);
  EXPECT_EQ(image.at<cv::Vec3b>(y(3.5), x + 10), cv::Vec3b(230, 190, 150));  // box fill
  EXPECT_EQ(image.at<cv::Vec3b>(y(2.5), x + 10), cv::Vec3b(230, 190, 150));
  EXPECT_EQ(image.at<cv::Vec3b>(y(4.5), x + 10), cv::Vec3b(255, 255, 255));  // beside the whisker
  EXPECT_THROW(BoxPlotPng("t", "m", {"a", "b"}, {{1}}), std::invalid_argument);
  EXPECT_THROW(BoxPlotPng("t", "m", {"a"}, {{}}), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
