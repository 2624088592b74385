#include "engine/pictures/raster.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "guidance/mapping/ellipse.h"

namespace evacsim::engine {
namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kInk{10, 20, 30};

// The pixels that are not white.
std::set<std::pair<int, int>> Inked(const Raster& image) {
  std::set<std::pair<int, int>> out;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      if (image.at(x, y) != kWhite) out.insert({x, y});
    }
  }
  return out;
}

bool IsInked(const Raster& image, int x, int y) {
  return image.at(x, y) == kInk;
}

TEST(Raster, FillsAndSetsWithClipping) {
  Raster image(4, 3, {1, 2, 3});
  EXPECT_EQ(image.width(), 4);
  EXPECT_EQ(image.height(), 3);
  EXPECT_EQ(image.pixels().size(), 4u * 3u * 3u);
  EXPECT_EQ(image.at(3, 2), (Rgb{1, 2, 3}));
  image.Set(3, 2, kInk);
  EXPECT_EQ(image.at(3, 2), kInk);
  // Row-major RGB, top row first.
  EXPECT_EQ(image.pixels()[(2 * 4 + 3) * 3 + 2], 30);
  image.Set(-1, 0, kInk);
  image.Set(4, 0, kInk);
  image.Set(0, 3, kInk);
  image.Set(0, -1, kInk);
  Raster expected(4, 3, {1, 2, 3});
  expected.Set(3, 2, kInk);
  EXPECT_EQ(image.pixels(), expected.pixels());  // the writes off the canvas changed nothing
  EXPECT_THROW(image.at(4, 0), std::out_of_range);
  EXPECT_THROW(image.at(0, -1), std::out_of_range);
}

TEST(Raster, RejectsBadSizes) {
  EXPECT_THROW(Raster(0, 5), std::invalid_argument);
  EXPECT_THROW(Raster(5, -1), std::invalid_argument);
  EXPECT_THROW(Raster(Raster::kMaxSide + 1, 1), std::invalid_argument);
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
  Raster image(20, 10);
  DrawLine(image, {2.5, 5.5}, {10.5, 5.5}, kInk);
  std::set<std::pair<int, int>> expected;
  for (int x = 2; x <= 10; ++x) expected.insert({x, 5});
  EXPECT_EQ(Inked(image), expected);
}

TEST(DrawLine, VerticalAndDiagonal) {
  Raster image(12, 12);
  DrawLine(image, {3.5, 9.5}, {3.5, 1.5}, kInk);
  for (int y = 1; y <= 9; ++y) EXPECT_TRUE(IsInked(image, 3, y)) << y;
  EXPECT_EQ(Inked(image).size(), 9u);

  Raster diagonal(12, 12);
  DrawLine(diagonal, {0.5, 0.5}, {9.5, 9.5}, kInk);
  std::set<std::pair<int, int>> expected;
  for (int i = 0; i <= 9; ++i) expected.insert({i, i});
  EXPECT_EQ(Inked(diagonal), expected);
}

TEST(DrawLine, ShallowLineHasOnePixelPerColumnWithoutGaps) {
  Raster image(40, 20);
  DrawLine(image, {1.2, 3.7}, {37.9, 15.1}, kInk);
  int previous_y = -1;
  for (int x = 1; x <= 37; ++x) {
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
    // Within half a pixel of the true line at the column centre.
    const double y_true = 3.7 + (x + 0.5 - 1.2) * (15.1 - 3.7) / (37.9 - 1.2);
    EXPECT_EQ(y_at, int(std::floor(y_true))) << "column " << x;
    previous_y = y_at;
  }
}

TEST(DrawLine, ThicknessWidensAcrossTheLine) {
  Raster image(30, 15);
  DrawLine(image, {5.5, 7.5}, {25.5, 7.5}, kInk, 3.0);
  for (int y = 6; y <= 8; ++y) EXPECT_TRUE(IsInked(image, 15, y)) << y;
  EXPECT_FALSE(IsInked(image, 15, 5));
  EXPECT_FALSE(IsInked(image, 15, 9));
}

TEST(DrawLine, ClipsAtTheBordersAndIgnoresNonFinite) {
  Raster image(20, 10);
  DrawLine(image, {-100.0, 5.5}, {100.0, 5.5}, kInk);
  for (int x = 0; x < 20; ++x) EXPECT_TRUE(IsInked(image, x, 5)) << x;
  EXPECT_EQ(Inked(image).size(), 20u);

  Raster off(20, 10);
  DrawLine(off, {-1e15, -1e15}, {1e15, -1e15}, kInk, 5.0);  // entirely above: no time, no ink
  DrawLine(off, {-50.0, 30.0}, {-10.0, 40.0}, kInk);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DrawLine(off, {nan, 1.0}, {5.0, 5.0}, kInk);
  DrawLine(off, {1.0, 1.0}, {5.0, 5.0}, kInk, nan);
  EXPECT_TRUE(Inked(off).empty());

  Raster corner(10, 10);
  DrawLine(corner, {-5.0, -5.0}, {1e12, 1e12}, kInk, 4.0);  // through the canvas and far out
  EXPECT_TRUE(IsInked(corner, 0, 0));
  EXPECT_TRUE(IsInked(corner, 9, 9));
}

TEST(DrawPolyline, JoinsItsPoints) {
  Raster image(20, 20);
  DrawPolyline(image, {{2.5, 2.5}, {12.5, 2.5}, {12.5, 12.5}}, kInk);
  EXPECT_TRUE(IsInked(image, 2, 2));
  EXPECT_TRUE(IsInked(image, 12, 2));
  EXPECT_TRUE(IsInked(image, 12, 7));
  EXPECT_TRUE(IsInked(image, 12, 12));
  EXPECT_EQ(Inked(image).size(), 21u);
  DrawPolyline(image, {}, kInk);  // nothing to draw
}

TEST(FillCircle, CoversThePixelCentresWithinTheRadius) {
  Raster image(21, 21);
  FillCircle(image, {10.5, 10.5}, 3.0, kInk);
  // Lattice points within 3 of the origin: 29.
  EXPECT_EQ(Inked(image).size(), 29u);
  EXPECT_TRUE(IsInked(image, 13, 10));
  EXPECT_TRUE(IsInked(image, 7, 10));
  EXPECT_TRUE(IsInked(image, 10, 13));
  EXPECT_TRUE(IsInked(image, 10, 7));
  EXPECT_FALSE(IsInked(image, 14, 10));
  EXPECT_FALSE(IsInked(image, 13, 13));

  Raster dot(5, 5);
  FillCircle(dot, {2.2, 3.9}, 0.1, kInk);  // smaller than a pixel: its own pixel
  EXPECT_EQ(Inked(dot), (std::set<std::pair<int, int>>{{2, 3}}));
}

TEST(FillCircle, ClipsAtTheBorders) {
  Raster image(10, 10);
  FillCircle(image, {0.5, 0.5}, 3.0, kInk);
  FillCircle(image, {9.5, 9.5}, 100.0, kInk);
  FillCircle(image, {-1e300, 5.0}, 1e300, kInk);
  EXPECT_EQ(Inked(image).size(), 100u);
}

TEST(DrawCircle, HitsItsExtremePointsAndNotTheCentre) {
  Raster image(41, 41);
  DrawCircle(image, {20.5, 20.5}, 10.0, kInk);
  EXPECT_TRUE(IsInked(image, 30, 20));
  EXPECT_TRUE(IsInked(image, 10, 20));
  EXPECT_TRUE(IsInked(image, 20, 30));
  EXPECT_TRUE(IsInked(image, 20, 10));
  EXPECT_FALSE(IsInked(image, 31, 20));
  EXPECT_FALSE(IsInked(image, 9, 20));
  EXPECT_FALSE(IsInked(image, 20, 20));
  // Every ring pixel is within a pixel of the circle, and the ring is closed:
  // each row it spans has ink.
  for (const auto& [x, y] : Inked(image)) {
    EXPECT_NEAR(std::hypot(x + 0.5 - 20.5, y + 0.5 - 20.5), 10.0, 1.0) << x << "," << y;
  }
  for (int y = 10; y <= 30; ++y) {
    int count = 0;
    for (int x = 0; x < 41; ++x) count += IsInked(image, x, y);
    EXPECT_GE(count, 1) << "row " << y;
  }
}

TEST(DrawCircle, PartlyOffTheCanvas) {
  Raster image(10, 10);
  DrawCircle(image, {0.5, 5.5}, 4.0, kInk);
  EXPECT_TRUE(IsInked(image, 4, 5));
  DrawCircle(image, {1e9, 1e9}, 5.0, kInk);
}

// The map frame of these tests: 10 x 10 m at 0.1 m per pixel.
const PixelFrame kFrame{Eigen::Vector2d::Zero(), 0.1, 100};

TEST(DrawEllipse, PassesThroughTheExtremePoints) {
  Raster image(100, 100);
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
  Raster image(100, 100);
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
  Raster image(100, 100);
  DrawEllipse(image, kFrame, guidance::EllipseFromAxes({0.0, 0.0}, 3.0, 3.0), kInk);
  EXPECT_FALSE(Inked(image).empty());
  DrawEllipse(image, kFrame, guidance::EllipseFromAxes({1e6, 1e6}, 3.0, 3.0), kInk);
  DrawEllipse(image, kFrame, guidance::EllipseFromAxes({5.0, 5.0}, 1e7, 1e7), kInk);
  guidance::Ellipse bad;
  bad.shape << 1.0, 2.0, 2.0, 1.0;  // indefinite
  EXPECT_THROW(DrawEllipse(image, kFrame, bad, kInk), std::invalid_argument);
}

TEST(DrawText, DrawsTheGlyphPixels) {
  Raster image(20, 12);
  DrawText(image, 2, 3, "T", kInk);
  for (int x = 2; x <= 6; ++x) EXPECT_TRUE(IsInked(image, x, 3)) << x;  // the bar
  for (int y = 4; y <= 9; ++y) EXPECT_TRUE(IsInked(image, 4, y)) << y;  // the stem
  EXPECT_EQ(Inked(image).size(), 11u);

  Raster big(20, 20);
  DrawText(big, 0, 0, "T", kInk, 2);
  EXPECT_EQ(Inked(big).size(), 44u);
  EXPECT_TRUE(IsInked(big, 9, 1));
  EXPECT_FALSE(IsInked(big, 10, 0));
}

TEST(DrawText, LowerCaseAsUpperAndUnknownAsQuestionMark) {
  Raster lower(60, 10);
  Raster upper(60, 10);
  DrawText(lower, 1, 1, "cross 3", kInk);
  DrawText(upper, 1, 1, "CROSS 3", kInk);
  EXPECT_EQ(lower.pixels(), upper.pixels());
  EXPECT_FALSE(Inked(upper).empty());

  Raster odd(10, 10);
  Raster question(10, 10);
  DrawText(odd, 1, 1, "~", kInk);
  DrawText(question, 1, 1, "?", kInk);
  EXPECT_EQ(odd.pixels(), question.pixels());

  Raster clipped(5, 5);
  DrawText(clipped, -1, -1, "WIDE TEXT", kInk, 3);  // clipped, no crash
  EXPECT_FALSE(Inked(clipped).empty());
}

TEST(DrawText, Metrics) {
  EXPECT_EQ(TextWidth(""), 0);
  EXPECT_EQ(TextWidth("A"), 5);
  EXPECT_EQ(TextWidth("AB"), 11);
  EXPECT_EQ(TextWidth("AB", 2), 22);
  EXPECT_EQ(TextHeight(), 7);
  EXPECT_EQ(TextHeight(3), 21);
}

TEST(FillRect, HalfOpenAndClipped) {
  Raster image(10, 10);
  FillRect(image, 2, 3, 5, 4, kInk);
  EXPECT_EQ(Inked(image), (std::set<std::pair<int, int>>{{2, 3}, {3, 3}, {4, 3}}));
  FillRect(image, -5, -5, 100, 100, kInk);
  EXPECT_EQ(Inked(image).size(), 100u);
  Raster frame(10, 10);
  DrawRect(frame, 1, 1, 5, 4, kInk);
  EXPECT_EQ(Inked(frame).size(), 10u);
  EXPECT_FALSE(IsInked(frame, 2, 2));
}

}  // namespace
}  // namespace evacsim::engine
