#include "engine/pictures/box_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "engine/common/statistics.h"
#include "engine/pictures/canvas.h"

namespace evacsim::engine {
namespace {

constexpr int kWidth = 640, kHeight = 480;
constexpr int kLeft = 80, kRight = 20, kTop = 50, kBottom = 60;
constexpr Rgb kInk{40, 40, 40}, kBox{150, 190, 230}, kGrid{225, 225, 225}, kMedian{200, 40, 40};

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

// The centre of pixel (x, y), as the canvas helpers take points.
Eigen::Vector2d At(int x, int y) {
  return {x + 0.5, y + 0.5};
}

// Text with its box's top centred on x.
void CentredText(cv::Mat& image, const std::string& text, int x, int top, double scale) {
  DrawText(image, {x - TextSize(text, scale).width / 2, top}, text, kInk, scale);
}

void DrawAxis(cv::Mat& image, double top, const std::string& unit) {
  const int plot_h = kHeight - kTop - kBottom;
  for (int k = 0; k <= 5; ++k) {
    const int y = kTop + plot_h - plot_h * k / 5;
    DrawLine(image, At(kLeft, y), At(kWidth - kRight, y), kGrid);
    char label[32];
    std::snprintf(label, sizeof label, "%.3g", top * k / 5);
    DrawText(image, {kLeft - 50, y - 5}, label, kInk, 0.45);
  }
  DrawText(image, {kLeft - 50, kTop - 25}, unit, kInk, 0.45);
}

void DrawBox(cv::Mat& image, const Box& b, int x, int half, double top) {
  const int plot_h = kHeight - kTop - kBottom;
  const auto y = [&](double v) { return int(std::lround(kTop + plot_h * (1.0 - v / top))); };
  DrawLine(image, At(x, y(b.low)), At(x, y(b.q1)), kInk);
  DrawLine(image, At(x, y(b.q3)), At(x, y(b.high)), kInk);
  for (const double w : {b.low, b.high}) {
    DrawLine(image, At(x - half / 2, y(w)), At(x + half / 2, y(w)), kInk);
  }
  const cv::Rect box(cv::Point(x - half, y(b.q3)), cv::Point(x + half, y(b.q1) + 1));
  cv::rectangle(image, box, ToScalar(kBox), cv::FILLED);
  cv::rectangle(image, box, ToScalar(kInk), 1);
  DrawLine(image, At(x - half, y(b.median)), At(x + half, y(b.median)), kMedian, 2);
  for (const double o : b.outliers) {
    cv::circle(image, {x, y(o)}, 3, ToScalar(kInk), 1, cv::LINE_AA);
  }
}

}  // namespace

std::string BoxPlotPng(const std::string& title, const std::string& unit,
                       const std::vector<std::string>& names,
                       const std::vector<std::vector<double>>& values) {
  if (names.size() != values.size() || names.empty()) {
    throw std::invalid_argument("box plot: one sample per name is needed");
  }
  for (const auto& v : values) {
    if (v.empty()) throw std::invalid_argument("box plot: an empty sample");
  }
  cv::Mat image = MakeCanvas(kWidth, kHeight);
  const double top = AxisTop(values);
  DrawAxis(image, top, unit);
  CentredText(image, title, kWidth / 2, 12, 0.6);
  const int slot = (kWidth - kLeft - kRight) / int(names.size());
  for (size_t g = 0; g < names.size(); ++g) {
    const int x = kLeft + slot * int(g) + slot / 2;
    DrawBox(image, BoxOf(values[g]), x, std::min(40, slot / 4), top);
    CentredText(image, names[g], x, kHeight - kBottom + 12, 0.5);
  }
  return EncodePng(image);
}

}  // namespace evacsim::engine
