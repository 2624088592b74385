#include "engine/pictures/map_picture.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

#include "guidance/mapping/ellipse.h"
#include "guidance/mapping/occupancy_grid.h"

namespace evacsim::engine {
namespace {

namespace colors = map_colors;
using guidance::OccupancyGrid;

// 40 x 20 cells of 0.25 m (10 x 5 m) with its corner at (-3, 2); at
// max_pixels 400 that is 10 pixels per cell.
OccupancyGrid SmallGrid() {
  return OccupancyGrid(40, 20, 0.25, Eigen::Vector2d(-3.0, 2.0));
}
constexpr int kMaxPixels = 400;

MapPictureContent NoLegend() {
  MapPictureContent content;
  content.legend = false;
  return content;
}

Rgb PixelAt(const cv::Mat& image, const PixelFrame& frame, const Eigen::Vector2d& p) {
  const Eigen::Vector2i px = frame.PixelOf(p);
  return ColorAt(image, px.x(), px.y());
}

int CountColor(const cv::Mat& image, Rgb c) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) n += ColorAt(image, x, y) == c;
  }
  return n;
}

TEST(MapPictureFrame, ScalesToFitMaxPixels) {
  // Depot's size: 2 pixels per cell at the default 1600.
  const OccupancyGrid depot(604, 307, 0.05, Eigen::Vector2d(-10.0, -5.0));
  const PixelFrame frame = MapPictureFrame(depot);
  EXPECT_DOUBLE_EQ(frame.metres_per_pixel, 0.025);
  EXPECT_EQ(frame.height, 614);
  EXPECT_EQ(frame.origin, depot.origin);
  const cv::Mat image = DrawMapPicture(depot, {});
  EXPECT_EQ(image.cols, 1208);
  EXPECT_EQ(image.rows, 614);

  // Exactly the limit: 1 pixel per cell; larger: a fraction.
  EXPECT_DOUBLE_EQ(MapPictureFrame(OccupancyGrid(1600, 10, 0.1, {0, 0})).metres_per_pixel, 0.1);
  const OccupancyGrid wide(3000, 100, 0.1, Eigen::Vector2d::Zero());
  const cv::Mat shrunk = DrawMapPicture(wide, NoLegend());
  EXPECT_EQ(shrunk.cols, 1600);
  EXPECT_EQ(shrunk.rows, 54);  // ceil(100 * 1600 / 3000)
  EXPECT_EQ(SmallGrid().width * 10, DrawMapPicture(SmallGrid(), NoLegend(), kMaxPixels).cols);
}

TEST(MapPictureFrame, RejectsBadInput) {
  EXPECT_THROW(MapPictureFrame(OccupancyGrid()), std::invalid_argument);
  EXPECT_THROW(MapPictureFrame(SmallGrid(), 0), std::invalid_argument);
  OccupancyGrid no_resolution = SmallGrid();
  no_resolution.resolution = 0.0;
  EXPECT_THROW(MapPictureFrame(no_resolution), std::invalid_argument);
  OccupancyGrid short_cells = SmallGrid();
  short_cells.cells.pop_back();
  EXPECT_THROW(MapPictureFrame(short_cells), std::invalid_argument);
}

TEST(DrawMapPicture, CellsColouredByOccupancy) {
  OccupancyGrid grid = SmallGrid();
  grid.at(5, 15) = OccupancyGrid::kOccupied;
  grid.at(6, 15) = OccupancyGrid::kUnknown;
  OccupancyGrid inflated = grid;
  inflated.at(7, 15) = OccupancyGrid::kOccupied;
  MapPictureContent content = NoLegend();
  content.inflated = &inflated;
  const cv::Mat image = DrawMapPicture(grid, content, kMaxPixels);
  const PixelFrame frame = MapPictureFrame(grid, kMaxPixels);
  EXPECT_EQ(PixelAt(image, frame, grid.CellCenter(5, 15)), colors::kOccupied);
  EXPECT_EQ(PixelAt(image, frame, grid.CellCenter(6, 15)), colors::kUnknown);
  EXPECT_EQ(PixelAt(image, frame, grid.CellCenter(7, 15)), colors::kInflated);
  EXPECT_EQ(PixelAt(image, frame, grid.CellCenter(8, 15)), colors::kFree);
  EXPECT_EQ(PixelAt(image, frame, grid.CellCenter(30, 5)), colors::kFree);
  // The whole 10 x 10 block of the occupied cell, and nothing more.
  EXPECT_EQ(CountColor(image, colors::kOccupied), 100);
  EXPECT_EQ(CountColor(image, colors::kUnknown), 100);
  EXPECT_EQ(CountColor(image, colors::kInflated), 100);
}

TEST(DrawMapPicture, TopOfTheImageIsTheLargestY) {
  OccupancyGrid grid = SmallGrid();
  for (int x = 0; x < grid.width; ++x) grid.at(x, grid.height - 1) = OccupancyGrid::kOccupied;
  grid.at(0, 0) = OccupancyGrid::kUnknown;  // bottom-left corner
  const cv::Mat image = DrawMapPicture(grid, NoLegend(), kMaxPixels);
  for (int x = 0; x < image.cols; x += 37) {
    EXPECT_EQ(ColorAt(image, x, 0), colors::kOccupied) << x;
    EXPECT_EQ(ColorAt(image, x, 9), colors::kOccupied) << x;
    EXPECT_EQ(ColorAt(image, x, 10), colors::kFree) << x;
  }
  EXPECT_EQ(ColorAt(image, 0, image.rows - 1), colors::kUnknown);
  EXPECT_EQ(ColorAt(image, 9, image.rows - 10), colors::kUnknown);
  EXPECT_EQ(ColorAt(image, 10, image.rows - 1), colors::kFree);
  EXPECT_EQ(ColorAt(image, image.cols - 1, image.rows - 1), colors::kFree);
}

TEST(DrawMapPicture, DownscalingKeepsThinWalls) {
  OccupancyGrid grid(3000, 100, 0.1, Eigen::Vector2d::Zero());
  for (int y = 0; y < grid.height; ++y) grid.at(1501, y) = OccupancyGrid::kOccupied;
  const cv::Mat image = DrawMapPicture(grid, NoLegend());
  const int x = 1501 * 1600 / 3000;
  for (int y = 0; y < image.rows; ++y) EXPECT_EQ(ColorAt(image, x, y), colors::kOccupied) << y;
}

TEST(DrawMapPicture, TurningPointsColouredByType) {
  const OccupancyGrid grid = SmallGrid();
  MapPictureContent content = NoLegend();
  content.turns = {{grid.CellCenter(10, 10), "T"},
                   {grid.CellCenter(20, 5), "quarter"},
                   {grid.CellCenter(30, 15), "cross"},
                   {grid.CellCenter(35, 4), "other"}};
  const cv::Mat image = DrawMapPicture(grid, content, kMaxPixels);
  const PixelFrame frame = MapPictureFrame(grid, kMaxPixels);
  EXPECT_EQ(PixelAt(image, frame, grid.CellCenter(10, 10)), colors::kT);
  EXPECT_EQ(colors::kT, (Rgb{255, 0, 255}));  // magenta
  EXPECT_EQ(PixelAt(image, frame, grid.CellCenter(20, 5)), colors::kQuarter);
  EXPECT_EQ(PixelAt(image, frame, grid.CellCenter(30, 15)), colors::kCross);
  EXPECT_EQ(PixelAt(image, frame, grid.CellCenter(35, 4)), colors::kOther);
  // A filled disc, ringed: well away from it is free again.
  EXPECT_EQ(PixelAt(image, frame, grid.CellCenter(13, 10)), colors::kFree);
  EXPECT_EQ(TurnColor("cross"), colors::kCross);
  EXPECT_THROW(TurnColor("U"), std::invalid_argument);
}

TEST(DrawMapPicture, EllipseOutlinePassesThroughItsExtremePoint) {
  const OccupancyGrid grid = SmallGrid();
  const PixelFrame frame = MapPictureFrame(grid, kMaxPixels);
  MapPictureContent content = NoLegend();
  // Centred on a pixel centre, so the extreme points are pixel centres too.
  const Eigen::Vector2d center = frame.ToWorld({205.5, 95.5});
  content.ellipses = {guidance::EllipseFromAxes(center, 2.0, 1.0),
                      guidance::EllipseFromAxes(frame.ToWorld({60.5, 60.5}), 0.5, 0.5)};
  const cv::Mat image = DrawMapPicture(grid, content, kMaxPixels);
  EXPECT_EQ(ColorAt(image, 285, 95), EllipseColor(0));  // +2 m in x: 80 pixels right
  EXPECT_EQ(ColorAt(image, 125, 95), EllipseColor(0));
  EXPECT_EQ(ColorAt(image, 205, 55), EllipseColor(0));  // +1 m in y: 40 pixels up
  EXPECT_EQ(ColorAt(image, 205, 135), EllipseColor(0));
  EXPECT_EQ(ColorAt(image, 205, 95), colors::kFree);   // outline only
  EXPECT_EQ(ColorAt(image, 80, 60), EllipseColor(1));  // the second one, in the next colour
  EXPECT_NE(EllipseColor(0), EllipseColor(1));
  EXPECT_EQ(EllipseColor(8), EllipseColor(0));
}

TEST(DrawMapPicture, GraphRouteMarkersAndPaths) {
  const OccupancyGrid grid = SmallGrid();
  const PixelFrame frame = MapPictureFrame(grid, kMaxPixels);
  MapPictureContent content = NoLegend();
  content.nodes = {{-2.0, 3.0}, {2.0, 3.0}, {2.0, 6.0}};
  content.edges = {{0, 1}, {1, 2}};
  content.route = {{-2.0, 6.5}, {6.0, 6.5}};
  content.human_path = {{-2.5, 5.5}, {6.0, 5.5}};
  content.uav_path = {{-2.5, 5.0}, {6.0, 5.0}};
  content.start = Eigen::Vector2d(-2.0, 4.0);
  content.goal = Eigen::Vector2d(6.0, 3.0);
  const cv::Mat image = DrawMapPicture(grid, content, kMaxPixels);
  EXPECT_EQ(PixelAt(image, frame, {-2.0, 3.0}), colors::kNode);
  EXPECT_EQ(PixelAt(image, frame, {0.0, 3.0}), colors::kEdge);
  EXPECT_EQ(PixelAt(image, frame, {2.0, 4.5}), colors::kEdge);
  EXPECT_EQ(PixelAt(image, frame, {2.0, 6.5}), colors::kRoute);
  EXPECT_EQ(PixelAt(image, frame, {2.0, 6.5 + 0.025}), colors::kRoute);  // thick
  EXPECT_EQ(PixelAt(image, frame, {0.0, 5.5}), colors::kHumanPath);
  EXPECT_EQ(PixelAt(image, frame, {0.0, 5.0}), colors::kUavPath);
  EXPECT_EQ(PixelAt(image, frame, {-2.0, 4.0}), colors::kStart);
  EXPECT_EQ(PixelAt(image, frame, {6.0, 3.0}), colors::kGoal);
  // The flag flies from a pole above the goal, at pixel (360, 160).
  EXPECT_EQ(frame.PixelOf({6.0, 3.0}), Eigen::Vector2i(360, 160));
  EXPECT_EQ(ColorAt(image, 363, 152), colors::kGoal);
  EXPECT_EQ(ColorAt(image, 360, 151), colors::kOutline);
}

TEST(DrawMapPicture, LegendListsTheFourTypesInTheEmptiestCorner) {
  OccupancyGrid grid = SmallGrid();
  // Walls fill the top right, so the legend goes top left.
  for (int y = 10; y < grid.height; ++y) {
    for (int x = 20; x < grid.width; ++x) grid.at(x, y) = OccupancyGrid::kOccupied;
  }
  MapPictureContent content;  // no turns: the colours can only come from the legend
  const cv::Mat image = DrawMapPicture(grid, content, kMaxPixels);
  for (const Rgb c : {colors::kQuarter, colors::kT, colors::kCross, colors::kOther}) {
    EXPECT_GT(CountColor(image, c), 10) << c;
  }
  EXPECT_EQ(CountColor(image, colors::kRoute), 0);  // only what is drawn is listed
  // The legend's dots are all in the top-left quarter.
  int left = 0;
  for (int y = 0; y < image.rows / 2; ++y) {
    for (int x = 0; x < image.cols / 2; ++x) left += ColorAt(image, x, y) == colors::kT;
  }
  EXPECT_EQ(left, CountColor(image, colors::kT));
  // The walls (the top right quarter) stay whole; the legend frame and text
  // are the outline colour.
  int wall = 0;
  for (int y = 0; y < image.rows / 2; ++y) {
    for (int x = image.cols / 2; x < image.cols; ++x)
      wall += ColorAt(image, x, y) == colors::kOccupied;
  }
  EXPECT_EQ(wall, 20 * 10 * 100);
  EXPECT_GT(CountColor(image, colors::kOutline), 100);

  content.legend = false;
  EXPECT_EQ(CountColor(DrawMapPicture(grid, content, kMaxPixels), colors::kT), 0);
  // A route adds its entry, a line swatch in the route colour.
  content.route = {{-2.0, 3.0}, {0.0, 3.0}};
  const int route_without_legend =
      CountColor(DrawMapPicture(grid, content, kMaxPixels), colors::kRoute);
  content.legend = true;
  EXPECT_GT(CountColor(DrawMapPicture(grid, content, kMaxPixels), colors::kRoute),
            route_without_legend);
}

TEST(DrawMapPicture, LegendKeepsClearOfTheStartTheExitAndThePaths) {
  // An empty map: every corner is as empty as the next, and the first choice
  // (top right) holds the start, the top left the exit, and a path runs along
  // the bottom right. Only the bottom left is clear.
  const OccupancyGrid grid = SmallGrid();
  MapPictureContent content;
  content.start = Eigen::Vector2d(6.4, 6.6);
  content.goal = Eigen::Vector2d(-2.6, 6.6);
  content.human_path = {{6.8, 2.2}, {2.5, 2.2}};
  const cv::Mat image = DrawMapPicture(grid, content, kMaxPixels);
  const PixelFrame frame = MapPictureFrame(grid, kMaxPixels);
  EXPECT_EQ(PixelAt(image, frame, *content.start), colors::kStart);
  EXPECT_EQ(PixelAt(image, frame, {4.0, 2.2}), colors::kHumanPath);
  int bottom_left = 0;
  for (int y = image.rows / 2; y < image.rows; ++y) {
    for (int x = 0; x < image.cols / 2; ++x) bottom_left += ColorAt(image, x, y) == colors::kT;
  }
  EXPECT_GT(bottom_left, 10);
  EXPECT_EQ(bottom_left, CountColor(image, colors::kT));
}

TEST(DrawMapPicture, RejectsBadContent) {
  const OccupancyGrid grid = SmallGrid();
  MapPictureContent content;
  content.nodes = {{0.0, 3.0}};
  content.edges = {{0, 1}};
  EXPECT_THROW(DrawMapPicture(grid, content, kMaxPixels), std::invalid_argument);
  content.edges.clear();
  content.turns = {{{0.0, 3.0}, "roundabout"}};
  EXPECT_THROW(DrawMapPicture(grid, content, kMaxPixels), std::invalid_argument);
  content.turns.clear();
  const OccupancyGrid other(10, 10, 0.25, grid.origin);
  content.inflated = &other;
  EXPECT_THROW(DrawMapPicture(grid, content, kMaxPixels), std::invalid_argument);
  content.inflated = nullptr;
  guidance::Ellipse bad;
  bad.shape << -1.0, 0.0, 0.0, 1.0;
  content.ellipses = {bad};
  EXPECT_THROW(DrawMapPicture(grid, content, kMaxPixels), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
