#include "engine/pictures/canvas.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <ostream>
#include <stdexcept>
#include <vector>

namespace evacsim::engine {

namespace {

constexpr double kPi = 3.14159265358979323846;

// OpenCV's sub-pixel positions: integers with kShift fractional bits.
constexpr int kShift = 4;
constexpr double kOne = 1 << kShift;

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// floor(v) as an int, kept far from the int range so that an absurd
// coordinate cannot overflow; such a pixel is off any canvas anyway.
int FloorIndex(double v) {
  constexpr double kLimit = 1 << 30;
  return static_cast<int>(std::floor(std::clamp(v, -kLimit, kLimit)));
}

// A point as OpenCV takes it, whose integer coordinates are pixel centres.
// Only for points already clipped near the canvas, so that it cannot overflow.
cv::Point Fixed(const Eigen::Vector2d& p) {
  return {cvRound((p.x() - 0.5) * kOne), cvRound((p.y() - 0.5) * kOne)};
}

// Liang-Barsky: cuts the segment a-b to the box; false if nothing is left.
bool ClipSegment(Eigen::Vector2d* a, Eigen::Vector2d* b, double x0, double y0, double x1,
                 double y1) {
  const Eigen::Vector2d d = *b - *a;
  double t0 = 0.0;
  double t1 = 1.0;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a->x() - x0, x1 - a->x(), a->y() - y0, y1 - a->y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  const Eigen::Vector2d start = *a;
  *a = start + t0 * d;
  *b = start + t1 * d;
  return true;
}

// Whether the box [x0, x1] x [y0, y1] (pixel coordinates) can touch the canvas.
bool TouchesCanvas(const cv::Mat& image, double x0, double y0, double x1, double y1) {
  return x1 >= -1.0 && y1 >= -1.0 && x0 <= image.cols + 1.0 && y0 <= image.rows + 1.0;
}

// Enough samples that a chord strays from a curve of largest radius
// `radius_px` by well under a pixel (the sagitta is at most 1 / (8 radius)).
int CurveSamples(double radius_px) {
  return static_cast<int>(std::clamp(std::ceil(2.0 * kPi * radius_px), 16.0, 65536.0));
}

int TextThickness(double scale) {
  return std::max(1, static_cast<int>(std::lround(1.6 * scale)));
}

}  // namespace

std::ostream& operator<<(std::ostream& out, Rgb c) {
  return out << "(" << int(c.r) << ", " << int(c.g) << ", " << int(c.b) << ")";
}

cv::Mat MakeCanvas(int width, int height, Rgb fill) {
  if (width < 1 || height < 1 || width > kMaxCanvasSide || height > kMaxCanvasSide) {
    throw std::invalid_argument("canvas size must be 1.." + std::to_string(kMaxCanvasSide) +
                                " on each side (got " + std::to_string(width) + "x" +
                                std::to_string(height) + ")");
  }
  return cv::Mat(height, width, CV_8UC3, ToScalar(fill));
}

Rgb ColorAt(const cv::Mat& image, int x, int y) {
  if (x < 0 || y < 0 || x >= image.cols || y >= image.rows) {
    throw std::out_of_range("pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") is outside the " + std::to_string(image.cols) + "x" +
                            std::to_string(image.rows) + " canvas");
  }
  const cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
  return {p[2], p[1], p[0]};
}

Eigen::Vector2i PixelFrame::PixelOf(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d q = ToPixel(p);
  return {FloorIndex(q.x()), FloorIndex(q.y())};
}

void DrawLine(cv::Mat& image, const Eigen::Vector2d& from, const Eigen::Vector2d& to, Rgb color,
              int thickness) {
  if (!from.allFinite() || !to.allFinite() || thickness < 1) return;
  thickness = std::min(thickness, image.cols + image.rows);
  const double margin = thickness + 1.0;
  Eigen::Vector2d a = from;
  Eigen::Vector2d b = to;
  if (!ClipSegment(&a, &b, -margin, -margin, image.cols + margin, image.rows + margin)) return;
  cv::line(image, Fixed(a), Fixed(b), ToScalar(color), thickness,
           thickness > 1 ? cv::LINE_AA : cv::LINE_8, kShift);
}

void DrawPolyline(cv::Mat& image, const std::vector<Eigen::Vector2d>& points, Rgb color,
                  int thickness) {
  if (points.size() == 1) DrawLine(image, points[0], points[0], color, thickness);
  for (std::size_t i = 1; i < points.size(); ++i) {
    DrawLine(image, points[i - 1], points[i], color, thickness);
  }
}

void FillCircle(cv::Mat& image, const Eigen::Vector2d& center, double radius, Rgb color) {
  if (!center.allFinite()) return;
  if (!(radius > 0.0)) radius = 0.0;
  radius = std::min(radius, double(image.cols + image.rows));
  if (!TouchesCanvas(image, center.x() - radius, center.y() - radius, center.x() + radius,
                     center.y() + radius)) {
    return;
  }
  cv::circle(image, Fixed(center), cvRound(radius * kOne), ToScalar(color), cv::FILLED, cv::LINE_AA,
             kShift);
  // The anti-aliased edge may leave a tiny disc's own pixel half-tinted.
  const int x = FloorIndex(center.x());
  const int y = FloorIndex(center.y());
  if (x >= 0 && y >= 0 && x < image.cols && y < image.rows) {
    image.at<cv::Vec3b>(y, x) = cv::Vec3b(color.b, color.g, color.r);
  }
}

void DrawEllipse(cv::Mat& image, const PixelFrame& frame, const guidance::Ellipse& ellipse,
                 Rgb color, int thickness) {
  guidance::ValidateEllipse(ellipse, "ellipse");
  if (!(frame.metres_per_pixel > 0.0) || !std::isfinite(frame.metres_per_pixel)) {
    throw std::invalid_argument("pixel frame needs metres_per_pixel finite and > 0");
  }
  // Boundary points center + A [cos t, sin t] with A = L^-T, shape = L L^T:
  // then (A u)^T shape (A u) = |u|^2 = 1. (cv::ellipse would round the angle
  // to whole degrees.)
  const Eigen::LLT<Eigen::Matrix2d> llt(ellipse.shape);
  const Eigen::Matrix2d a_world = llt.matrixU().solve(Eigen::Matrix2d::Identity());  // U^-1 = L^-T
  const Eigen::Matrix2d inverse = a_world * a_world.transpose();                     // shape^-1
  const double mpp = frame.metres_per_pixel;
  const Eigen::Vector2d c = frame.ToPixel(ellipse.center);
  const double half_x = std::sqrt(inverse(0, 0)) / mpp + thickness;
  const double half_y = std::sqrt(inverse(1, 1)) / mpp + thickness;
  if (!TouchesCanvas(image, c.x() - half_x, c.y() - half_y, c.x() + half_x, c.y() + half_y)) {
    return;
  }
  // The largest semi-axis: the square root of shape^-1's largest eigenvalue.
  const double half_trace = 0.5 * inverse.trace();
  const double determinant = inverse(0, 0) * inverse(1, 1) - inverse(0, 1) * inverse(1, 0);
  const double largest =
      half_trace + std::sqrt(std::max(0.0, half_trace * half_trace - determinant));
  const int n = CurveSamples(std::sqrt(largest) / mpp);
  const auto point_at = [&](int k) {
    const double t = 2.0 * kPi * k / n;
    return frame.ToPixel(ellipse.center + a_world * Eigen::Vector2d(std::cos(t), std::sin(t)));
  };
  // Segment by segment, each clipped: a huge ellipse may cross the canvas.
  Eigen::Vector2d previous = point_at(n - 1);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d p = point_at(k);
    DrawLine(image, previous, p, color, thickness);
    previous = p;
  }
}

void DrawText(cv::Mat& image, cv::Point top_left, const std::string& text, Rgb color,
              double scale) {
  int baseline = 0;
  const int thickness = TextThickness(scale);
  const cv::Size above = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  cv::putText(image, text, top_left + cv::Point(0, above.height), kFont, scale, ToScalar(color),
              thickness, cv::LINE_AA);
}

cv::Size TextSize(const std::string& text, double scale) {
  int baseline = 0;
  const cv::Size above = cv::getTextSize(text, kFont, scale, TextThickness(scale), &baseline);
  return {above.width, above.height + baseline};
}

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
