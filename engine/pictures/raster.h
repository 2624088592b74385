// A small RGB canvas with the drawing primitives the top-down pictures need
// (map.png, trajectory.png). No image library: WritePng (engine/png_writer.h)
// turns it into a file.
//
// Pixel coordinates are continuous: pixel (i, j) covers [i, i+1) x [j, j+1)
// and its centre is (i + 0.5, j + 0.5); row 0 is the top. Every primitive is
// clipped at the border, so drawing off the canvas (or with NaN coordinates)
// is harmless.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <string_view>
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

class Raster {
 public:
  // Throws std::invalid_argument unless 1 <= width, height <= kMaxSide.
  Raster(int width, int height, Rgb fill = {255, 255, 255});

  static constexpr int kMaxSide = 1 << 15;

  int width() const { return width_; }
  int height() const { return height_; }
  bool InBounds(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  // Throws std::out_of_range outside the canvas.
  Rgb at(int x, int y) const;
  // Does nothing outside the canvas.
  void Set(int x, int y, Rgb c) {
    if (!InBounds(x, y)) return;
    std::uint8_t* p = &pixels_[(std::size_t(y) * width_ + x) * 3];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
  // Row-major RGB bytes, row 0 (the top) first: width * height * 3 bytes.
  const std::vector<std::uint8_t>& pixels() const { return pixels_; }

 private:
  int width_;
  int height_;
  std::vector<std::uint8_t> pixels_;
};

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

// The pixels [x0, x1) x [y0, y1).
void FillRect(Raster& image, int x0, int y0, int x1, int y1, Rgb color);
// A one-pixel frame just inside [x0, x1) x [y0, y1).
void DrawRect(Raster& image, int x0, int y0, int x1, int y1, Rgb color);

// A straight segment, one pixel per step along its major axis (a DDA on the
// exact, unrounded end points). A thickness above 1 stamps a disc of that
// diameter at each step, which gives round caps and joins.
void DrawLine(Raster& image, const Eigen::Vector2d& from, const Eigen::Vector2d& to, Rgb color,
              double thickness = 1.0);
void DrawPolyline(Raster& image, const std::vector<Eigen::Vector2d>& points, Rgb color,
                  double thickness = 1.0);

// The pixels whose centre is within `radius` of `center`, and always the pixel
// holding `center`.
void FillCircle(Raster& image, const Eigen::Vector2d& center, double radius, Rgb color);
void DrawCircle(Raster& image, const Eigen::Vector2d& center, double radius, Rgb color,
                double thickness = 1.0);

// The boundary of a map-frame ellipse, through `frame`. Throws
// std::invalid_argument unless guidance::IsWellFormed(ellipse).
void DrawEllipse(Raster& image, const PixelFrame& frame, const guidance::Ellipse& ellipse,
                 Rgb color, double thickness = 1.0);

// Text in a built-in 5x7 bitmap font, each pixel drawn as a scale x scale
// block, with its top-left corner at (x, y). It has digits, letters (lower
// case is drawn as upper case), space and - . , : / ( ) _ % = + ?; any other
// character is drawn as '?'.
void DrawText(Raster& image, int x, int y, std::string_view text, Rgb color, int scale = 1);
// The size DrawText covers: 6 * scale per character less the last gap, and
// 7 * scale.
int TextWidth(std::string_view text, int scale = 1);
inline int TextHeight(int scale = 1) {
  return 7 * scale;
}

}  // namespace evacsim::engine
