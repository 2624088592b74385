#include "engine/pictures/raster.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>

namespace evacsim::engine {

namespace {

constexpr double kPi = 3.14159265358979323846;

// floor(v) as an int, kept far from the int range so that an absurd
// coordinate cannot overflow; such a pixel is off any canvas anyway.
int FloorIndex(double v) {
  constexpr double kLimit = 1 << 30;
  return static_cast<int>(std::floor(std::clamp(v, -kLimit, kLimit)));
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

void Plot(Raster& image, double x, double y, Rgb color, double thickness) {
  if (thickness <= 1.0) {
    image.Set(FloorIndex(x), FloorIndex(y), color);
  } else {
    FillCircle(image, {x, y}, 0.5 * thickness, color);
  }
}

// A closed curve through `count` samples of point(k), k = 0..count-1.
template <typename PointAt>
void DrawClosedCurve(Raster& image, int count, PointAt point_at, Rgb color, double thickness) {
  Eigen::Vector2d first = point_at(0);
  Eigen::Vector2d previous = first;
  for (int k = 1; k < count; ++k) {
    const Eigen::Vector2d p = point_at(k);
    DrawLine(image, previous, p, color, thickness);
    previous = p;
  }
  DrawLine(image, previous, first, color, thickness);
}

// Enough samples that a chord strays from a curve of largest radius
// `radius_px` by well under a pixel (the sagitta is at most 1 / (8 radius)).
int CurveSamples(double radius_px) {
  return static_cast<int>(std::clamp(std::ceil(2.0 * kPi * radius_px), 16.0, 65536.0));
}

// Whether the box [x0, x1] x [y0, y1] (pixel coordinates) can touch the canvas.
bool TouchesCanvas(const Raster& image, double x0, double y0, double x1, double y1) {
  return x1 >= -1.0 && y1 >= -1.0 && x0 <= image.width() + 1.0 && y0 <= image.height() + 1.0;
}

// The 5x7 font: seven rows from the top, bit 4 the leftmost column. Drawn from
// the HD44780 character set.
struct Glyph {
  char c;
  std::uint8_t rows[7];
};

// clang-format off
constexpr Glyph kGlyphs[] = {
  {' ', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},
  {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
  {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
  {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
  {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
  {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
  {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
  {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
  {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
  {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
  {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
  {'A', {0x0E, 0x11, 0x11, 0x11, 0x1F, 0x11, 0x11}},
  {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
  {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
  {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
  {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
  {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
  {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
  {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
  {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
  {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
  {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
  {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
  {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
  {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
  {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
  {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
  {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
  {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
  {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
  {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
  {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
  {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
  {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
  {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
  {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}},
  {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
  {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
  {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
  {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
  {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
  {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
  {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
  {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
  {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}},
  {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
  {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
  {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
  {'?', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04}},
};
// clang-format on

const Glyph& GlyphOf(char c) {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  const Glyph* unknown = nullptr;
  for (const Glyph& g : kGlyphs) {
    if (g.c == c) return g;
    if (g.c == '?') unknown = &g;
  }
  return *unknown;
}

}  // namespace

std::ostream& operator<<(std::ostream& out, Rgb c) {
  return out << "(" << int(c.r) << ", " << int(c.g) << ", " << int(c.b) << ")";
}

Raster::Raster(int width, int height, Rgb fill) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide) {
    throw std::invalid_argument("raster size must be 1.." + std::to_string(kMaxSide) +
                                " on each side (got " + std::to_string(width) + "x" +
                                std::to_string(height) + ")");
  }
  pixels_.resize(std::size_t(width) * height * 3);
  for (std::size_t i = 0; i < pixels_.size(); i += 3) {
    pixels_[i] = fill.r;
    pixels_[i + 1] = fill.g;
    pixels_[i + 2] = fill.b;
  }
}

Rgb Raster::at(int x, int y) const {
  if (!InBounds(x, y)) {
    throw std::out_of_range("pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") is outside the " + std::to_string(width_) + "x" +
                            std::to_string(height_) + " raster");
  }
  const std::uint8_t* p = &pixels_[(std::size_t(y) * width_ + x) * 3];
  return {p[0], p[1], p[2]};
}

Eigen::Vector2i PixelFrame::PixelOf(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d q = ToPixel(p);
  return {FloorIndex(q.x()), FloorIndex(q.y())};
}

void FillRect(Raster& image, int x0, int y0, int x1, int y1, Rgb color) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width());
  y1 = std::min(y1, image.height());
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) image.Set(x, y, color);
  }
}

void DrawRect(Raster& image, int x0, int y0, int x1, int y1, Rgb color) {
  if (x1 <= x0 || y1 <= y0) return;
  FillRect(image, x0, y0, x1, y0 + 1, color);
  FillRect(image, x0, y1 - 1, x1, y1, color);
  FillRect(image, x0, y0, x0 + 1, y1, color);
  FillRect(image, x1 - 1, y0, x1, y1, color);
}

void DrawLine(Raster& image, const Eigen::Vector2d& from, const Eigen::Vector2d& to, Rgb color,
              double thickness) {
  if (!from.allFinite() || !to.allFinite() || !(thickness > 0.0)) return;
  const double margin = std::min(thickness, double(image.width() + image.height())) + 1.0;
  Eigen::Vector2d a = from;
  Eigen::Vector2d b = to;
  if (!ClipSegment(&a, &b, -margin, -margin, image.width() + margin, image.height() + margin)) {
    return;
  }
  const Eigen::Vector2d d = b - a;
  // Step through the pixel columns (or rows) along the major axis, evaluating
  // the exact segment at each one's centre, clamped to the segment.
  const bool x_major = std::abs(d.x()) >= std::abs(d.y());
  const int axis = x_major ? 0 : 1;
  if (d[axis] == 0.0) {  // a single point
    Plot(image, a.x(), a.y(), color, thickness);
    return;
  }
  const double lo = std::min(a[axis], b[axis]);
  const double hi = std::max(a[axis], b[axis]);
  for (int i = FloorIndex(lo); i <= FloorIndex(hi); ++i) {
    const double major = std::clamp(i + 0.5, lo, hi);
    const double minor = a[1 - axis] + (major - a[axis]) / d[axis] * d[1 - axis];
    if (x_major) {
      Plot(image, major, minor, color, thickness);
    } else {
      Plot(image, minor, major, color, thickness);
    }
  }
}

void DrawPolyline(Raster& image, const std::vector<Eigen::Vector2d>& points, Rgb color,
                  double thickness) {
  if (points.size() == 1) DrawLine(image, points[0], points[0], color, thickness);
  for (std::size_t i = 1; i < points.size(); ++i) {
    DrawLine(image, points[i - 1], points[i], color, thickness);
  }
}

void FillCircle(Raster& image, const Eigen::Vector2d& center, double radius, Rgb color) {
  if (!center.allFinite()) return;
  if (!(radius > 0.0)) radius = 0.0;
  radius = std::min(radius, double(image.width() + image.height()));
  if (!TouchesCanvas(image, center.x() - radius, center.y() - radius, center.x() + radius,
                     center.y() + radius)) {
    return;
  }
  image.Set(FloorIndex(center.x()), FloorIndex(center.y()), color);
  const int x0 = std::max(FloorIndex(center.x() - radius), 0);
  const int x1 = std::min(FloorIndex(center.x() + radius), image.width() - 1);
  const int y0 = std::max(FloorIndex(center.y() - radius), 0);
  const int y1 = std::min(FloorIndex(center.y() + radius), image.height() - 1);
  const double r2 = radius * radius;
  for (int y = y0; y <= y1; ++y) {
    const double dy = y + 0.5 - center.y();
    for (int x = x0; x <= x1; ++x) {
      const double dx = x + 0.5 - center.x();
      if (dx * dx + dy * dy <= r2) image.Set(x, y, color);
    }
  }
}

void DrawCircle(Raster& image, const Eigen::Vector2d& center, double radius, Rgb color,
                double thickness) {
  if (!center.allFinite() || !std::isfinite(radius)) return;
  radius = std::max(radius, 0.0);
  const double reach = radius + thickness;
  if (!TouchesCanvas(image, center.x() - reach, center.y() - reach, center.x() + reach,
                     center.y() + reach)) {
    return;
  }
  const int n = CurveSamples(radius);
  DrawClosedCurve(
      image, n,
      [&](int k) {
        const double t = 2.0 * kPi * k / n;
        return Eigen::Vector2d(center + radius * Eigen::Vector2d(std::cos(t), std::sin(t)));
      },
      color, thickness);
}

void DrawEllipse(Raster& image, const PixelFrame& frame, const guidance::Ellipse& ellipse,
                 Rgb color, double thickness) {
  guidance::ValidateEllipse(ellipse, "ellipse");
  if (!(frame.metres_per_pixel > 0.0) || !std::isfinite(frame.metres_per_pixel)) {
    throw std::invalid_argument("pixel frame needs metres_per_pixel finite and > 0");
  }
  // Boundary points center + A [cos t, sin t] with A = L^-T, shape = L L^T:
  // then (A u)^T shape (A u) = |u|^2 = 1.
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
  const double largest =
      half_trace +
      std::sqrt(std::max(0.0, half_trace * half_trace -
                                  (inverse(0, 0) * inverse(1, 1) - inverse(0, 1) * inverse(1, 0))));
  const int n = CurveSamples(std::sqrt(largest) / mpp);
  DrawClosedCurve(
      image, n,
      [&](int k) {
        const double t = 2.0 * kPi * k / n;
        return frame.ToPixel(ellipse.center + a_world * Eigen::Vector2d(std::cos(t), std::sin(t)));
      },
      color, thickness);
}

void DrawText(Raster& image, int x, int y, std::string_view text, Rgb color, int scale) {
  scale = std::max(scale, 1);
  for (const char c : text) {
    const Glyph& glyph = GlyphOf(c);
    for (int row = 0; row < 7; ++row) {
      for (int col = 0; col < 5; ++col) {
        if ((glyph.rows[row] >> (4 - col)) & 1) {
          const int px = x + col * scale;
          const int py = y + row * scale;
          FillRect(image, px, py, px + scale, py + scale, color);
        }
      }
    }
    x += 6 * scale;
  }
}

int TextWidth(std::string_view text, int scale) {
  scale = std::max(scale, 1);
  return text.empty() ? 0 : int(text.size()) * 6 * scale - scale;
}

}  // namespace evacsim::engine
