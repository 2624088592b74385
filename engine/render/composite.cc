#include "engine/render/composite.h"

#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>

namespace evacsim::engine {
namespace {

void Place(const cv::Mat& view, const cv::Rect& where, const char* label, cv::Mat* canvas) {
  cv::Mat tile = (*canvas)(where);
  if (!view.empty()) cv::resize(view, tile, tile.size(), 0, 0, cv::INTER_AREA);
  const double scale = std::max(0.4, where.height / 400.0);
  const cv::Point at(6, int(22 * scale));
  cv::putText(tile, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.6 * scale, cv::Scalar(0, 0, 0), 3,
              cv::LINE_AA);
  cv::putText(tile, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.6 * scale, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  cv::rectangle(*canvas, where, cv::Scalar(40, 40, 40), 1);
}

}  // namespace

cv::Mat Compose(const CompositeViews& views, int width, int height, double time_s) {
  cv::Mat canvas(height, width, CV_8UC3, cv::Scalar(30, 30, 30));
  const int big = width * 2 / 3, small_h = height / 3;
  Place(views.chase, cv::Rect(0, 0, big, height), "chase", &canvas);
  Place(views.fpv, cv::Rect(big, 0, width - big, small_h), "person's view (70 deg)", &canvas);
  Place(views.side, cv::Rect(big, small_h, width - big, small_h), "side", &canvas);
  Place(views.top, cv::Rect(big, 2 * small_h, width - big, height - 2 * small_h), "top", &canvas);
  char text[32];
  std::snprintf(text, sizeof text, "t = %.1f s", time_s);
  const cv::Point at(8, height - 12);
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return canvas;
}

}  // namespace evacsim::engine
