#include "engine/pictures/map_picture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace evacsim::engine {

namespace {

namespace colors = map_colors;
using guidance::OccupancyGrid;

struct Layout {
  PixelFrame frame;
  int width = 0;  // pixels
  double pixels_per_cell = 1.0;
};

// Tolerance for products like 1600 / 3000 * 3000 that should be whole.
constexpr double kEps = 1e-6;

void ValidateGrid(const OccupancyGrid& grid, const std::string& name) {
  if (grid.width < 1 || grid.height < 1) {
    throw std::invalid_argument(name + " is empty (" + std::to_string(grid.width) + "x" +
                                std::to_string(grid.height) + " cells)");
  }
  if (grid.cells.size() != std::size_t(grid.width) * grid.height) {
    throw std::invalid_argument(name + " has " + std::to_string(grid.cells.size()) + " cells for " +
                                std::to_string(grid.width) + "x" + std::to_string(grid.height));
  }
  if (!(grid.resolution > 0.0) || !std::isfinite(grid.resolution) || !grid.origin.allFinite()) {
    throw std::invalid_argument(name + " needs a finite resolution > 0 and a finite origin");
  }
}

Layout MakeLayout(const OccupancyGrid& grid, int max_pixels) {
  ValidateGrid(grid, "map picture grid");
  if (max_pixels < 1) {
    throw std::invalid_argument("map picture max_pixels must be >= 1 (got " +
                                std::to_string(max_pixels) + ")");
  }
  const int longer = std::max(grid.width, grid.height);
  Layout layout;
  layout.pixels_per_cell =
      longer <= max_pixels ? std::floor(double(max_pixels) / longer) : double(max_pixels) / longer;
  const auto side = [&](int cells) {
    return std::max(1, static_cast<int>(std::ceil(cells * layout.pixels_per_cell - kEps)));
  };
  layout.width = side(grid.width);
  layout.frame.height = side(grid.height);
  layout.frame.origin = grid.origin;
  layout.frame.metres_per_pixel = grid.resolution / layout.pixels_per_cell;
  return layout;
}

// The pixels [lo, hi) of a cell along one axis, at least one, within [0, n).
std::pair<int, int> Span(double lo, double hi, int n) {
  const int a = std::clamp(static_cast<int>(std::floor(lo + kEps)), 0, n - 1);
  const int b = std::clamp(static_cast<int>(std::floor(hi + kEps)), a + 1, n);
  return {a, b};
}

// Paints the cells; where cells share a pixel (downscaling) the darkest wins.
void DrawCells(cv::Mat& image, const Layout& layout, const OccupancyGrid& grid,
               const OccupancyGrid* inflated) {
  enum Rank : std::uint8_t { kNone, kFreeRank, kInflatedRank, kUnknownRank, kOccupiedRank };
  const int w = image.cols;
  const int h = image.rows;
  std::vector<std::uint8_t> rank(std::size_t(w) * h, kNone);
  const double s = layout.pixels_per_cell;
  for (int cy = 0; cy < grid.height; ++cy) {
    const auto [y0, y1] = Span(h - (cy + 1) * s, h - cy * s, h);
    for (int cx = 0; cx < grid.width; ++cx) {
      const std::uint8_t cell = grid.at(cx, cy);
      std::uint8_t r = cell == OccupancyGrid::kFree       ? kFreeRank
                       : cell == OccupancyGrid::kOccupied ? kOccupiedRank
                                                          : kUnknownRank;
      if (r == kFreeRank && inflated != nullptr && inflated->at(cx, cy) != OccupancyGrid::kFree) {
        r = kInflatedRank;
      }
      const auto [x0, x1] = Span(cx * s, (cx + 1) * s, w);
      for (int y = y0; y < y1; ++y) {
        std::uint8_t* row = &rank[std::size_t(y) * w];
        for (int x = x0; x < x1; ++x) row[x] = std::max(row[x], r);
      }
    }
  }
  const auto bgr = [](Rgb c) { return cv::Vec3b(c.b, c.g, c.r); };
  const std::array<cv::Vec3b, 5> kColorOfRank = {bgr(colors::kFree), bgr(colors::kFree),
                                                 bgr(colors::kInflated), bgr(colors::kUnknown),
                                                 bgr(colors::kOccupied)};
  for (int y = 0; y < h; ++y) {
    cv::Vec3b* row = image.ptr<cv::Vec3b>(y);
    for (int x = 0; x < w; ++x) row[x] = kColorOfRank[rank[std::size_t(y) * w + x]];
  }
}

std::vector<Eigen::Vector2d> ToPixels(const PixelFrame& frame,
                                      const std::vector<Eigen::Vector2d>& points) {
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(points.size());
  for (const Eigen::Vector2d& p : points) pixels.push_back(frame.ToPixel(p));
  return pixels;
}

// A filled dot with a dark ring, so that it stands out on white and on grey.
void DrawMarker(cv::Mat& image, const Eigen::Vector2d& pixel, double radius, Rgb color) {
  FillCircle(image, pixel, radius + 1.0, colors::kOutline);
  FillCircle(image, pixel, radius, color);
}

// A red dot at the goal with a pennant flying from a pole above it.
void DrawGoalFlag(cv::Mat& image, const Eigen::Vector2d& pixel, int unit) {
  // Far off the canvas only the marker is tried (it clips; int pixels could overflow).
  if (pixel.allFinite() && pixel.cwiseAbs().maxCoeff() < 4.0 * kMaxCanvasSide) {
    const int x = static_cast<int>(std::floor(pixel.x()));
    const int y = static_cast<int>(std::floor(pixel.y()));
    const int pole = 10 * unit;
    // A triangle pointing right, from the top of the pole (OpenCV's integer
    // points are pixel centres), then the pole over its anti-aliased edge.
    const int flag_h = 5 * unit;
    const int flag_w = 7 * unit;
    const cv::Point triangle[] = {{x + unit, y - pole},
                                  {x + unit + flag_w - 1, y - pole + flag_h / 2},
                                  {x + unit, y - pole + flag_h - 1}};
    cv::fillConvexPoly(image, triangle, 3, ToScalar(colors::kGoal), cv::LINE_AA);
    cv::rectangle(image, cv::Rect(x, y - pole, unit, pole), ToScalar(colors::kOutline), cv::FILLED);
  }
  DrawMarker(image, pixel, 2.5 * unit, colors::kGoal);
}

struct LegendEntry {
  enum Kind { kDot, kLine } kind;
  Rgb color;
  std::string label;
};

// How many pixels of `box` are not white.
long long Drawn(const cv::Mat& image, const cv::Rect& box) {
  cv::Mat white;
  cv::inRange(image(box), ToScalar(colors::kFree), ToScalar(colors::kFree), white);
  return box.area() - cv::countNonZero(white);
}

// The legend box in the corner where it covers the fewest drawn (non-white)
// pixels, and above all the fewest `keep_clear` pixels (the start, the exit
// and the paths, which a reader must see); none if it would take more than
// half the picture either way.
void DrawLegend(cv::Mat& image, const std::vector<LegendEntry>& entries, int unit,
                const std::vector<Eigen::Vector2d>& keep_clear) {
  for (int scale = std::clamp(std::min(image.cols, image.rows) / 300, 1, 3); scale >= 1; --scale) {
    const double font = 0.3 * scale;  // capitals about 7 * scale pixels high
    const int pad = 3 * scale;
    const int dot_r = 3 * scale;
    const int swatch_w = 4 * dot_r;
    int text_w = 0;
    int text_h = 0;
    for (const LegendEntry& e : entries) {
      const cv::Size size = TextSize(e.label, font);
      text_w = std::max(text_w, size.width);
      text_h = std::max(text_h, size.height);
    }
    const int row_h = std::max(text_h, 2 * dot_r + 2) + 2 * scale;
    const int box_w = pad + swatch_w + pad + text_w + pad;
    const int box_h = pad + int(entries.size()) * row_h + pad;
    const int margin = 2 * scale;
    if (2 * (box_w + margin) > image.cols || 2 * (box_h + margin) > image.rows) continue;

    // Top right, top left, bottom right, bottom left: ties go to the first.
    const std::array<cv::Point, 4> corners = {{
        {image.cols - margin - box_w, margin},
        {margin, margin},
        {image.cols - margin - box_w, image.rows - margin - box_h},
        {margin, image.rows - margin - box_h},
    }};
    long long best = -1;
    cv::Point at = corners[0];
    for (const cv::Point& corner : corners) {
      long long covered = Drawn(image, cv::Rect(corner, cv::Size(box_w, box_h)));
      // One hidden point of a path outweighs any amount of map.
      const long long area = (long long)(box_w + 2 * margin) * (box_h + 2 * margin);
      for (const Eigen::Vector2d& p : keep_clear) {
        const bool inside = p.x() >= corner.x - margin && p.x() < corner.x + box_w + margin &&
                            p.y() >= corner.y - margin && p.y() < corner.y + box_h + margin;
        covered += inside ? area : 0;
      }
      if (best < 0 || covered < best) {
        best = covered;
        at = corner;
      }
    }
    const cv::Rect box(at, cv::Size(box_w, box_h));
    cv::rectangle(image, box, ToScalar(colors::kFree), cv::FILLED);
    cv::rectangle(image, box, ToScalar(colors::kOutline), 1);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const LegendEntry& e = entries[i];
      const int top = at.y + pad + int(i) * row_h;
      const double mid = top + 0.5 * row_h;
      const double swatch_x = at.x + pad + 0.5 * swatch_w;
      if (e.kind == LegendEntry::kDot) {
        DrawMarker(image, {swatch_x, mid}, dot_r, e.color);
      } else {
        DrawLine(image, {at.x + pad + 0.0, mid}, {at.x + pad + double(swatch_w), mid}, e.color,
                 std::max(2, unit));
      }
      const cv::Size size = TextSize(e.label, font);
      DrawText(image, {at.x + pad + swatch_w + pad, top + (row_h - size.height) / 2}, e.label,
               colors::kOutline, font);
    }
    return;
  }
}

}  // namespace

Rgb TurnColor(std::string_view type) {
  if (type == "quarter") return colors::kQuarter;
  if (type == "T") return colors::kT;
  if (type == "cross") return colors::kCross;
  if (type == "other") return colors::kOther;
  throw std::invalid_argument("unknown turn type '" + std::string(type) +
                              "' (expected quarter, T, cross or other)");
}

Rgb EllipseColor(std::size_t index) {
  // Mid tones that differ from the marker, route and path colours.
  constexpr std::array<Rgb, 8> kPalette = {{{31, 119, 180},
                                            {140, 86, 75},
                                            {188, 189, 34},
                                            {100, 100, 200},
                                            {0, 128, 128},
                                            {180, 120, 60},
                                            {120, 160, 90},
                                            {170, 90, 130}}};
  return kPalette[index % kPalette.size()];
}

PixelFrame MapPictureFrame(const OccupancyGrid& grid, int max_pixels) {
  return MakeLayout(grid, max_pixels).frame;
}

cv::Mat DrawMapPicture(const OccupancyGrid& grid, const MapPictureContent& content,
                       int max_pixels) {
  const Layout layout = MakeLayout(grid, max_pixels);
  if (content.inflated != nullptr) {
    ValidateGrid(*content.inflated, "inflated grid");
    if (content.inflated->width != grid.width || content.inflated->height != grid.height) {
      throw std::invalid_argument("inflated grid is " + std::to_string(content.inflated->width) +
                                  "x" + std::to_string(content.inflated->height) +
                                  " cells, the map " + std::to_string(grid.width) + "x" +
                                  std::to_string(grid.height));
    }
  }
  for (const auto& [a, b] : content.edges) {
    const int n = static_cast<int>(content.nodes.size());
    if (a < 0 || b < 0 || a >= n || b >= n) {
      throw std::invalid_argument("graph edge (" + std::to_string(a) + ", " + std::to_string(b) +
                                  ") is out of range for " + std::to_string(n) + " nodes");
    }
  }
  std::vector<Rgb> turn_colors;
  for (const MapPictureContent::Turn& turn : content.turns) {
    turn_colors.push_back(TurnColor(turn.type));
  }
  for (std::size_t i = 0; i < content.ellipses.size(); ++i) {
    guidance::ValidateEllipse(content.ellipses[i], "ellipse " + std::to_string(i));
  }

  const PixelFrame& frame = layout.frame;
  cv::Mat image = MakeCanvas(layout.width, frame.height, colors::kFree);
  DrawCells(image, layout, grid, content.inflated);

  // Marker sizes grow with the picture: 1 up to 1200 pixels, 2 up to 2000, ...
  const int unit =
      std::max(1, static_cast<int>(std::lround(std::max(image.cols, image.rows) / 800.0)));

  for (const auto& [a, b] : content.edges) {
    DrawLine(image, frame.ToPixel(content.nodes[a]), frame.ToPixel(content.nodes[b]),
             colors::kEdge);
  }
  for (std::size_t i = 0; i < content.ellipses.size(); ++i) {
    DrawEllipse(image, frame, content.ellipses[i], EllipseColor(i));
  }
  for (const Eigen::Vector2d& node : content.nodes) {
    FillCircle(image, frame.ToPixel(node), 1.5 * unit, colors::kNode);
  }
  DrawPolyline(image, ToPixels(frame, content.route), colors::kRoute, 2 * unit);
  DrawPolyline(image, ToPixels(frame, content.human_path), colors::kHumanPath, unit + 1);
  DrawPolyline(image, ToPixels(frame, content.uav_path), colors::kUavPath, unit + 1);
  for (std::size_t i = 0; i < content.turns.size(); ++i) {
    DrawMarker(image, frame.ToPixel(content.turns[i].position), 4 * unit, turn_colors[i]);
  }
  if (content.start) DrawMarker(image, frame.ToPixel(*content.start), 3 * unit, colors::kStart);
  if (content.goal) DrawGoalFlag(image, frame.ToPixel(*content.goal), unit);

  if (content.legend) {
    std::vector<LegendEntry> entries = {
        {LegendEntry::kDot, colors::kQuarter, "quarter turn"},
        {LegendEntry::kDot, colors::kT, "T-turn"},
        {LegendEntry::kDot, colors::kCross, "cross"},
        {LegendEntry::kDot, colors::kOther, "other"},
    };
    if (!content.route.empty()) entries.push_back({LegendEntry::kLine, colors::kRoute, "route"});
    if (!content.human_path.empty()) {
      entries.push_back({LegendEntry::kLine, colors::kHumanPath, "human"});
    }
    if (!content.uav_path.empty()) entries.push_back({LegendEntry::kLine, colors::kUavPath, "UAV"});
    if (content.start) entries.push_back({LegendEntry::kDot, colors::kStart, "start"});
    if (content.goal) entries.push_back({LegendEntry::kDot, colors::kGoal, "goal"});
    std::vector<Eigen::Vector2d> keep_clear;
    for (const auto* path : {&content.route, &content.human_path, &content.uav_path}) {
      const std::vector<Eigen::Vector2d> pixels = ToPixels(frame, *path);
      for (size_t i = 0; i < pixels.size(); ++i) {
        keep_clear.push_back(pixels[i]);
        if (i == 0) continue;
        // Route legs can be long: every few pixels along each segment.
        const int steps = int((pixels[i] - pixels[i - 1]).norm() / 4.0);
        for (int k = 1; k < steps; ++k) {
          keep_clear.push_back(pixels[i - 1] + (pixels[i] - pixels[i - 1]) * (double(k) / steps));
        }
      }
    }
    if (content.start) keep_clear.push_back(frame.ToPixel(*content.start));
    if (content.goal) keep_clear.push_back(frame.ToPixel(*content.goal));
    DrawLegend(image, entries, unit, keep_clear);
  }
  return image;
}

}  // namespace evacsim::engine
