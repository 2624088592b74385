#include "engine/pictures/canvas.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "guidance/mapping/ellipse.h"

namespace evacsim::engine {
namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kInk{10, 20, 30};

// The pixels that are not white.
std::set<std::pair<int, int>> Inked(const cv::Mat& image) {
  std::set<std::pair<int, int>> out;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      if (ColorAt(image, x, y) != kWhite) out.insert({x, y});
    }
  }
  return out;
}

// Exactly the ink colour (an anti-aliased edge is a blend).
bool IsInked(const cv::Mat& image, int x, int y) {
  return ColorAt(image, x, y) == kInk;
}

// Nearer the ink than white: the core of an anti-aliased stroke.
bool IsDark(const cv::Mat& image, int x, int y) {
  const Rgb c = ColorAt(image, x, y);
  return c.r + c.g + c.b < (255 * 3 + kInk.r + kInk.g + kInk.b) / 2;
}

TEST(Canvas, IsBgrAndReadsBackAsRgb) {
  const cv::Mat image = MakeCanvas(4, 3, {1, 2, 3});
  EXPECT_EQ(image.cols, 4);
  EXPECT_EQ(image.rows, 3);
  EXPECT_EQ(image.type(), CV_8UC3);
  EXPECT_EQ(ColorAt(image, 3, 2), (Rgb{1, 2, 3}));
  EXPECT_EQ(image.at<cv::Vec3b>(2, 3), cv::Vec3b(3, 2, 1));  // OpenCV's order
  EXPECT_THROW(ColorAt(image, 4, 0), std::out_of_range);
  EXPECT_THROW(ColorAt(image, 0, -1), std::out_of_range);
}

TEST(Canvas, RejectsBadSizes) {
  EXPECT_THROW(MakeCanvas(0, 5), std::invalid_argument);
  EXPECT_THROW(MakeCanvas(5, -1), std::invalid_argument);
  EXPECT_THROW(MakeCanvas(kMaxCanvasSide + 1, 1), std::invalid_argument);
}

TEST(PixelFrame, MapsYUpToImageYDown) {
  const PixelFrame frame{Eigen::Vector2d(-2.0, 1.0), 0.1, 100};
  EXPECT_TRUE(frame.ToPixel({-2.0, 1.0}).isApprox(Eigen::Vector2d(0.0, 100.0)));
  EXPECT_TRUE(frame.ToPixel({-1.0, 11.0}).isApprox(Eigen::Vector2d(10.0, 0.0)));
  EXPECT_EQ(frame.PixelOf({-1.95, 1.05}), Eigen::Vector2i(0, 99));  // bottom-left pixel
  EXPECT_EQ(frame.PixelOf({-1.95, 10.95}), Eigen::Vector2i(0, 0));  // top-left pixel
  const Eigen::Vector2d p(3.3, 4.4);
  EXPECT_TRUE(frame.ToWorld(frame.ToPixel(p)).isApprox(p));
}

TEST(DrawLine, HorizontalHitsExactlyItsPixels) {
  cv::Mat image = MakeCanvas(20, 10);
  DrawLine(image, {2.5, 5.5}, {10.5, 5.5}, kInk);
  std::set<std::pair<int, int>> expected;
  for (int x = 2; x <= 10; ++x) expected.insert({x, 5});
  EXPECT_EQ(Inked(image), expected);
}

TEST(DrawLine, VerticalAndDiagonal) {
  cv::Mat image = MakeCanvas(12, 12);
  DrawLine(image, {3.5, 9.5}, {3.5, 1.5}, kInk);
  for (int y = 1; y <= 9; ++y) EXPECT_TRUE(IsInked(image, 3, y)) << y;
  EXPECT_EQ(Inked(image).size(), 9u);

  cv::Mat diagonal = MakeCanvas(12, 12);
  DrawLine(diagonal, {0.5, 0.5}, {9.5, 9.5}, kInk);
  std::set<std::pair<int, int>> expected;
  for (int i = 0; i <= 9; ++i) expected.insert({i, i});
  EXPECT_EQ(Inked(diagonal), expected);
}

TEST(DrawLine, ShallowLineHasOnePixelPerColumnWithoutGaps) {
  cv::Mat image = MakeCanvas(40, 20);
  DrawLine(image, {1.2, 3.7}, {37.9, 15.1}, kInk);
  int previous_y = -1;
  for (int x = 2; x <= 36; ++x) {  // the columns between the end points' own
    int count = 0;
    int y_at = -1;
    for (int y = 0; y < 20; ++y) {
      if (IsInked(image, x, y)) {
        ++count;
        y_at = y;
      }
    }
    ASSERT_EQ(count, 1) << "column " << x;
    if (previous_y >= 0) {
      EXPECT_LE(std::abs(y_at - previous_y), 1) << "column " << x;
    }
    // The pixel the true line crosses at the column centre, or its neighbour.
    const double y_true = 3.7 + (x + 0.5 - 1.2) * (15.1 - 3.7) / (37.9 - 1.2);
    EXPECT_NEAR(y_at + 0.5, y_true, 1.0) << "column " << x;
    previous_y = y_at;
  }
}

TEST(DrawLine, ThicknessWidensAcrossTheLine) {
  cv::Mat image = MakeCanvas(30, 15);
  DrawLine(image, {5.5, 7.5}, {25.5, 7.5}, kInk, 2);  // OpenCV's 2: three pixels across
  for (int y = 6; y <= 8; ++y) EXPECT_TRUE(IsInked(image, 15, y)) << y;
  // Beyond them only a pale anti-aliased fringe.
  for (int y : {5, 9}) EXPECT_FALSE(IsDark(image, 15, y)) << y;
  for (int y : {4, 10}) EXPECT_EQ(ColorAt(image, 15, y), kWhite) << y;
}

TEST(DrawLine, ClipsAtTheBordersAndIgnoresNonFinite) {
  cv::Mat image = MakeCanvas(20, 10);
  DrawLine(image, {-100.0, 5.5}, {100.0, 5.5}, kInk);
  for (int x = 0; x < 20; ++x) EXPECT_TRUE(IsInked(image, x, 5)) << x;
  EXPECT_EQ(Inked(image).size(), 20u);

  cv::Mat off = MakeCanvas(20, 10);
  DrawLine(off, {-1e15, -1e15}, {1e15, -1e15}, kInk, 5);  // entirely above: no time, no ink
  DrawLine(off, {-50.0, 30.0}, {-10.0, 40.0}, kInk);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DrawLine(off, {nan, 1.0}, {5.0, 5.0}, kInk);
  DrawLine(off, {1.0, 1.0}, {5.0, 5.0}, kInk, 0);
  EXPECT_TRUE(Inked(off).empty());

  cv::Mat corner = MakeCanvas(10, 10);
  DrawLine(corner, {-5.0, -5.0}, {1e12, 1e12}, kInk, 4);  // through the canvas and far out
  EXPECT_TRUE(IsInked(corner, 0, 0));
  EXPECT_TRUE(IsInked(corner, 9, 9));
}

TEST(DrawPolyline, JoinsItsPoints) {
  cv::Mat image = MakeCanvas(20, 20);
  DrawPolyline(image, {{2.5, 2.5}, {12.5, 2.5}, {12.5, 12.5}}, kInk);
  EXPECT_TRUE(IsInked(image, 2, 2));
  EXPECT_TRUE(IsInked(image, 12, 2));
  EXPECT_TRUE(IsInked(image, 12, 7));
  EXPECT_TRUE(IsInked(image, 12, 12));
  EXPECT_EQ(Inked(image).size(), 21u);
  DrawPolyline(image, {}, kInk);  // nothing to draw
}

TEST(FillCircle, CoversItsRadius) {
  cv::Mat image = MakeCanvas(21, 21);
  FillCircle(image, {10.5, 10.5}, 3.0, kInk);
  // Solid inside, a paler rim (OpenCV's anti-aliasing reaches about a pixel
  // out), nothing beyond.
  for (const auto& [x, y] : {std::pair{10, 10}, {12, 10}, {8, 10}, {10, 12}, {10, 8}, {11, 11}}) {
    EXPECT_TRUE(IsInked(image, x, y)) << x << "," << y;
  }
  for (const auto& [x, y] : Inked(image)) {
    EXPECT_LE(std::hypot(x + 0.5 - 10.5, y + 0.5 - 10.5), 4.5) << x << "," << y;
  }
  EXPECT_GE(Inked(image).size(), 21u);  // the 21 pixel centres within 2.5

  cv::Mat dot = MakeCanvas(5, 5);
  FillCircle(dot, {2.2, 3.9}, 0.1, kInk);  // smaller than a pixel: its own pixel
  EXPECT_TRUE(IsInked(dot, 2, 3));
}

TEST(FillCircle, ClipsAtTheBorders) {
  cv::Mat image = MakeCanvas(10, 10);
  FillCircle(image, {0.5, 0.5}, 3.0, kInk);
  EXPECT_TRUE(IsInked(image, 0, 0));
  FillCircle(image, {9.5, 9.5}, 100.0, kInk);
  FillCircle(image, {-1e300, 5.0}, 1e300, kInk);
  EXPECT_EQ(Inked(image).size(), 100u);
}

// The map frame of these tests: 10 x 10 m at 0.1 m per pixel.
const PixelFrame kFrame{Eigen::Vector2d::Zero(), 0.1, 100};

TEST(DrawEllipse, PassesThroughTheExtremePoints) {
  cv::Mat image = MakeCanvas(100, 100);
  // Centre at pixel centre (50.5, 50.5); semi-axes 3 m along x and 2 m along y.
  const guidance::Ellipse e = guidance::EllipseFromAxes({5.05, 4.95}, 3.0, 2.0);
  DrawEllipse(image, kFrame, e, kInk);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(8.05, 4.95), Eigen::Vector2d(2.05, 4.95),
                                   Eigen::Vector2d(5.05, 6.95), Eigen::Vector2d(5.05, 2.95)}) {
    const Eigen::Vector2i px = kFrame.PixelOf(p);
    EXPECT_TRUE(IsInked(image, px.x(), px.y())) << p.transpose() << " -> " << px.transpose();
  }
  EXPECT_EQ(kFrame.PixelOf({5.05, 6.95}), Eigen::Vector2i(50, 30));  // y up: the top extreme
  EXPECT_FALSE(IsInked(image, 50, 50));
}

TEST(DrawEllipse, RotatedOutlineStaysOnTheBoundary) {
  cv::Mat image = MakeCanvas(100, 100);
  const guidance::Ellipse e = guidance::EllipseFromAxes({5.0, 5.0}, 4.0, 1.5, 0.5);
  DrawEllipse(image, kFrame, e, kInk);
  const double tolerance = 1.0 / 15.0;  // one pixel over the 15-pixel minor semi-axis
  const auto inked = Inked(image);
  ASSERT_GT(inked.size(), 100u);
  for (const auto& [x, y] : inked) {
    const double level = e.Level(kFrame.ToWorld({x + 0.5, y + 0.5}));
    EXPECT_NEAR(std::sqrt(level), 1.0, tolerance) << x << "," << y;
  }
  // And every boundary point has ink in its pixel or a neighbour's.
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(0.5).toRotationMatrix();
  for (int k = 0; k < 360; ++k) {
    const double t = k * 3.14159265358979323846 / 180.0;
    const Eigen::Vector2d p = e.center + r * Eigen::Vector2d(4.0 * std::cos(t), 1.5 * std::sin(t));
    const Eigen::Vector2i px = kFrame.PixelOf(p);
    bool near = false;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) near = near || inked.count({px.x() + dx, px.y() + dy});
    }
    EXPECT_TRUE(near) << "t = " << k << " deg";
  }
}

TEST(DrawEllipse, ClipsAndRejectsMalformed) {
  cv::Mat image = MakeCanvas(100, 100);
  DrawEllipse(image, kFrame, guidance::EllipseFromAxes({0.0, 0.0}, 3.0, 3.0), kInk);
  EXPECT_FALSE(Inked(image).empty());
  DrawEllipse(image, kFrame, guidance::EllipseFromAxes({1e6, 1e6}, 3.0, 3.0), kInk);
  DrawEllipse(image, kFrame, guidance::EllipseFromAxes({5.0, 5.0}, 1e7, 1e7), kInk);
  guidance::Ellipse bad;
  bad.shape << 1.0, 2.0, 2.0, 1.0;  // indefinite
  EXPECT_THROW(DrawEllipse(image, kFrame, bad, kInk), std::invalid_argument);
}

TEST(DrawText, InksItsBoxOnly) {
  cv::Mat image = MakeCanvas(120, 40);
  const cv::Point at(10, 8);
  const cv::Size size = TextSize("T-turn", 0.5);
  EXPECT_GT(size.width, 20);
  EXPECT_GT(size.height, 8);
  DrawText(image, at, "T-turn", kInk, 0.5);
  const auto inked = Inked(image);
  EXPECT_GT(inked.size(), 20u);
  int dark = 0;
  for (const auto& [x, y] : inked) {
    EXPECT_GE(x, at.x - 1);
    EXPECT_LE(x, at.x + size.width);
    EXPECT_GE(y, at.y - 1);
    EXPECT_LE(y, at.y + size.height);
    dark += IsDark(image, x, y);
  }
  EXPECT_GT(dark, 20);  // anti-aliased strokes, with dark cores
  // The bar of the T is in the box's top rows.
  int bar = 0;
  for (int y = at.y; y <= at.y + 1; ++y) {
    for (int x = at.x; x < at.x + 10; ++x) bar += IsDark(image, x, y);
  }
  EXPECT_GE(bar, 5);

  const cv::Size larger = TextSize("T-turn", 1.0);
  EXPECT_GT(larger.width, size.width);
  EXPECT_GT(larger.height, size.height);
  cv::Mat clipped = MakeCanvas(5, 5);
  DrawText(clipped, {-3, -3}, "WIDE TEXT", kInk, 1.0);  // clipped, no crash
  EXPECT_FALSE(Inked(clipped).empty());
}

std::uint32_t BigEndian32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) |
         (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

// A deterministic pattern that distinguishes x, y and channel.
cv::Mat Pattern(int w, int h) {
  cv::Mat image = MakeCanvas(w, h);
  std::uint32_t state = 12345;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      state = state * 1664525u + 1013904223u;
      image.at<cv::Vec3b>(y, x) =
          cv::Vec3b(std::uint8_t(x * 7 + y), std::uint8_t(state >> 24), std::uint8_t(y * 3));
    }
  }
  return image;
}

TEST(EncodePng, SignatureAndAnRgbHeader) {
  const std::string png = EncodePng(MakeCanvas(7, 5, {1, 2, 3}));
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(BigEndian32(png, 16), 7u);
  EXPECT_EQ(BigEndian32(png, 20), 5u);
  EXPECT_EQ(png[24], 8);  // bit depth
  EXPECT_EQ(png[25], 2);  // colour type: RGB
  EXPECT_EQ(png.substr(png.size() - 8, 4), "IEND");
}

TEST(EncodePng, DecodesBackToTheExactPixels) {
  for (const auto& [w, h] : {std::pair{1, 1}, std::pair{7, 5}, std::pair{3, 40}, std::pair{64, 1},
                             std::pair{800, 600}}) {
    const cv::Mat image = Pattern(w, h);
    const std::string png = EncodePng(image);
    const cv::Mat decoded =
        cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(decoded.type(), CV_8UC3) << w << "x" << h;
    ASSERT_EQ(decoded.size(), image.size()) << w << "x" << h;
    EXPECT_EQ(cv::norm(decoded, image, cv::NORM_INF), 0.0) << w << "x" << h;
  }
  // The colour reads back as drawn: RGB in the file, BGR in OpenCV.
  const std::string png = EncodePng(MakeCanvas(2, 2, {200, 100, 50}));
  const cv::Mat decoded =
      cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_COLOR);
  EXPECT_EQ(ColorAt(decoded, 1, 1), (Rgb{200, 100, 50}));
}

TEST(EncodePng, RefusesAnEmptyImage) {
  EXPECT_THROW(EncodePng(cv::Mat()), std::runtime_error);
}

}  // namespace
}  // namespace evacsim::engine
