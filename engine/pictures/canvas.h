// The canvas of the top-down pictures (map.png, trajectory.png and the video's
// frames): a cv::Mat of 8-bit BGR pixels, OpenCV's order, drawn with OpenCV,
// and its PNG bytes.
//
// The helpers here take points in continuous pixel coordinates: pixel (i, j)
// covers [i, i+1) x [j, j+1) and its centre is (i + 0.5, j + 0.5); row 0 is
// the top. They hand OpenCV sub-pixel positions (its fixed-point `shift`),
// clip far-off geometry first and skip non-finite points, so drawing off the
// canvas (or with NaN coordinates) is harmless. One-pixel lines are drawn
// exactly (no anti-aliasing), so that thin outlines keep their colour; thick
// lines, discs and text are anti-aliased.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "guidance/mapping/ellipse.h"

namespace evacsim::engine {

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
};
constexpr bool operator==(Rgb a, Rgb b) {
  return a.r == b.r && a.g == b.g && a.b == b.b;
}
constexpr bool operator!=(Rgb a, Rgb b) {
  return !(a == b);
}
// "(r, g, b)", so that test failures show the colour.
std::ostream& operator<<(std::ostream& out, Rgb c);

// The colour as OpenCV draws it (blue, green, red).
inline cv::Scalar ToScalar(Rgb c) {
  return cv::Scalar(c.b, c.g, c.r);
}

// The longest side a canvas may have.
inline constexpr int kMaxCanvasSide = 1 << 15;

// A width x height canvas (CV_8UC3) filled with `fill`. Throws
// std::invalid_argument unless 1 <= width, height <= kMaxCanvasSide.
cv::Mat MakeCanvas(int width, int height, Rgb fill = {255, 255, 255});

// The colour of pixel (x, y). Throws std::out_of_range outside the canvas.
Rgb ColorAt(const cv::Mat& image, int x, int y);

// The map frame (metres, y up) to pixel coordinates (y down): the map point
// `origin` is the bottom-left corner of the picture, whose height in pixels is
// `height`.
struct PixelFrame {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double metres_per_pixel = 1.0;
  int height = 0;

  Eigen::Vector2d ToPixel(const Eigen::Vector2d& p) const {
    return {(p.x() - origin.x()) / metres_per_pixel,
            height - (p.y() - origin.y()) / metres_per_pixel};
  }
  Eigen::Vector2d ToWorld(const Eigen::Vector2d& pixel) const {
    return {origin.x() + pixel.x() * metres_per_pixel,
            origin.y() + (height - pixel.y()) * metres_per_pixel};
  }
  // The pixel holding the map point p (may be off the canvas).
  Eigen::Vector2i PixelOf(const Eigen::Vector2d& p) const;
};

// A straight segment, `thickness` as cv::line takes it: 1 is one pixel per
// step, and more is about thickness + 1 pixels across, anti-aliased, with
// round caps (so polylines have round joins).
void DrawLine(cv::Mat& image, const Eigen::Vector2d& from, const Eigen::Vector2d& to, Rgb color,
              int thickness = 1);
void DrawPolyline(cv::Mat& image, const std::vector<Eigen::Vector2d>& points, Rgb color,
                  int thickness = 1);

// A filled disc; one smaller than a pixel still marks the pixel it is in.
void FillCircle(cv::Mat& image, const Eigen::Vector2d& center, double radius, Rgb color);

// The boundary of a map-frame ellipse, through `frame`. Throws
// std::invalid_argument unless guidance::IsWellFormed(ellipse) and the frame
// has a finite metres_per_pixel > 0.
void DrawEllipse(cv::Mat& image, const PixelFrame& frame, const guidance::Ellipse& ellipse,
                 Rgb color, int thickness = 1);

// Text in OpenCV's Hershey simplex font with the top-left corner of its box
// (TextSize) at `top_left`. `scale` is OpenCV's font scale: at 1 a capital is
// about 22 pixels high.
void DrawText(cv::Mat& image, cv::Point top_left, const std::string& text, Rgb color, double scale);
// The box DrawText covers: from the top of the tallest letter to the bottom
// of the descenders.
cv::Size TextSize(const std::string& text, double scale);

// The PNG file of a canvas (8-bit RGB), by cv::imencode, for the caller to
// write with WriteFileAtomically once everything of a run is drawn. Throws
// std::runtime_error if OpenCV cannot encode it.
std::string EncodePng(const cv::Mat& image);

}  // namespace evacsim::engine
