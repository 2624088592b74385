#include "engine/analysis/box_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "engine/common/statistics.h"

namespace evacsim::engine {
namespace {

constexpr int kWidth = 640, kHeight = 480;
constexpr int kLeft = 80, kRight = 20, kTop = 50, kBottom = 60;
const cv::Scalar kInk(40, 40, 40), kBox(230, 190, 150), kGrid(225, 225, 225);

struct Box {
  double q1, median, q3, low, high;
  std::vector<double> outliers;
};

Box BoxOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  Box b{Percentile(v, 0.25), Median(v), Percentile(v, 0.75), 0.0, 0.0, {}};
  const double reach = 1.5 * (b.q3 - b.q1);
  b.low = b.q3;
  b.high = b.q1;
  for (const double x : v) {
    if (x < b.q1 - reach || x > b.q3 + reach) {
      b.outliers.push_back(x);
    } else {
      b.low = std::min(b.low, x);
      b.high = std::max(b.high, x);
    }
  }
  return b;
}

// The value axis, from 0 (both metrics are non-negative) to a round top.
double AxisTop(const std::vector<std::vector<double>>& values) {
  double top = 0.0;
  for (const auto& v : values) top = std::max(top, *std::max_element(v.begin(), v.end()));
  if (top <= 0.0) return 1.0;
  const double unit = std::pow(10.0, std::floor(std::log10(top)));
  return std::ceil(top / unit * 2.0) / 2.0 * unit;
}

void Text(cv::Mat& image, const std::string& text, cv::Point at, double scale, bool centred) {
  int base = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
  if (centred) at.x -= size.width / 2;
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, kInk, 1, cv::LINE_AA);
}

void DrawAxis(cv::Mat& image, double top, const std::string& unit) {
  const int plot_h = kHeight - kTop - kBottom;
  for (int k = 0; k <= 5; ++k) {
    const int y = kTop + plot_h - plot_h * k / 5;
    cv::line(image, {kLeft, y}, {kWidth - kRight, y}, kGrid, 1);
    char label[32];
    std::snprintf(label, sizeof label, "%.3g", top * k / 5);
    Text(image, label, {kLeft - 50, y + 5}, 0.45, false);
  }
  Text(image, unit, {kLeft - 50, kTop - 15}, 0.45, false);
}

void DrawBox(cv::Mat& image, const Box& b, int x, int half, double top) {
  const int plot_h = kHeight - kTop - kBottom;
  const auto y = [&](double v) { return int(std::lround(kTop + plot_h * (1.0 - v / top))); };
  cv::line(image, {x, y(b.low)}, {x, y(b.q1)}, kInk, 1, cv::LINE_AA);
  cv::line(image, {x, y(b.q3)}, {x, y(b.high)}, kInk, 1, cv::LINE_AA);
  for (const double w : {b.low, b.high}) {
    cv::line(image, {x - half / 2, y(w)}, {x + half / 2, y(w)}, kInk, 1, cv::LINE_AA);
  }
  const cv::Rect box(cv::Point(x - half, y(b.q3)), cv::Point(x + half, y(b.q1) + 1));
  cv::rectangle(image, box, kBox, cv::FILLED);
  cv::rectangle(image, box, kInk, 1);
  cv::line(image, {x - half, y(b.median)}, {x + half, y(b.median)}, cv::Scalar(40, 40, 200), 2);
  for (const double o : b.outliers) cv::circle(image, {x, y(o)}, 3, kInk, 1, cv::LINE_AA);
}

}  // namespace

std::vector<unsigned char> BoxPlotPng(const std::string& title, const std::string& unit,
                                      const std::vector<std::string>& names,
                                      const std::vector<std::vector<double>>& values) {
  if (names.size() != values.size() || names.empty()) {
    throw std::invalid_argument("box plot: one sample per name is needed");
  }
  for (const auto& v : values) {
    if (v.empty()) throw std::invalid_argument("box plot: an empty sample");
  }
  cv::Mat image(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const double top = AxisTop(values);
  DrawAxis(image, top, unit);
  Text(image, title, {kWidth / 2, 30}, 0.6, true);
  const int slot = (kWidth - kLeft - kRight) / int(names.size());
  for (size_t g = 0; g < names.size(); ++g) {
    const int x = kLeft + slot * int(g) + slot / 2;
    DrawBox(image, BoxOf(values[g]), x, std::min(40, slot / 4), top);
    Text(image, names[g], {x, kHeight - kBottom + 25}, 0.5, true);
  }
  std::vector<unsigned char> png;
  cv::imencode(".png", image, png);
  return png;
}

}  // namespace evacsim::engine
