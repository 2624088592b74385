#include "app/play_frame.h"

#include <opencv2/imgproc.hpp>

namespace evacsim::app {

namespace {

constexpr int kInsetDivisor = 4;  // the inset is a quarter of the frame's width and height
constexpr int kMarginPx = 8;

void Inset(const cv::Mat& view, cv::Mat* frame) {
  const cv::Rect where(frame->cols - view.cols - kMarginPx, kMarginPx, view.cols, view.rows);
  view.copyTo((*frame)(where));
  cv::rectangle(*frame, where, cv::Scalar(255, 255, 255), 1);
}

// White on a dark band along the bottom, readable over any view.
void StatusLine(const std::string& text, cv::Mat* frame) {
  constexpr int kBandPx = 24;
  const cv::Rect band(0, frame->rows - kBandPx, frame->cols, kBandPx);
  (*frame)(band) *= 0.35;
  cv::putText(*frame, text, cv::Point(kMarginPx, frame->rows - 7), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace

cv::Mat PlayFrame(engine::TrialRenderer& renderer, const engine::Actors& actors,
                  const std::string& status) {
  const engine::RenderSettings& s = renderer.settings();
  cv::Mat frame = renderer.RenderView(engine::View::kFpv, actors, s.width, s.height);
  Inset(renderer.RenderView(engine::View::kChase, actors, s.width / kInsetDivisor,
                            s.height / kInsetDivisor),
        &frame);
  StatusLine(status, &frame);
  return frame;
}

}  // namespace evacsim::app
