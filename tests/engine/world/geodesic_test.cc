// GridGeodesic: the 8-connected Dijkstra distance pulled taut, against
// straight lines, hand-computed polylines around walls, sealed regions and the
// committed simple map.
#include "engine/world/geodesic.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

#include "engine/maps/map_server.h"
#include "guidance/mapping/occupancy_grid.h"
#include "guidance/mapping/offline_map.h"
#include "tests/figures.h"

namespace evacsim::engine {
namespace {

using Eigen::Vector2d;
using guidance::OccupancyGrid;
using testing::RecordFigure;

constexpr double kRes = 0.1;

// A free size_m x size_m grid at 0.1 m, its corner at the origin.
OccupancyGrid OpenGrid(double size_m) {
  const int n = int(std::lround(size_m / kRes));
  return OccupancyGrid(n, n, kRes, Vector2d::Zero(), OccupancyGrid::kFree);
}

// Sets the cells whose centres are in [x0, x1) x [y0, y1) to `value`.
void Fill(OccupancyGrid* grid, double x0, double y0, double x1, double y1,
          std::uint8_t value = OccupancyGrid::kOccupied) {
  for (int y = 0; y < grid->height; ++y) {
    for (int x = 0; x < grid->width; ++x) {
      const Vector2d c = grid->CellCenter(x, y);
      if (c.x() >= x0 && c.x() < x1 && c.y() >= y0 && c.y() < y1) grid->at(x, y) = value;
    }
  }
}

TEST(GridGeodesic, StraightLinesInTheOpenAreTheEuclideanDistance) {
  const OccupancyGrid grid = OpenGrid(20.0);
  const Vector2d from(2.03, 1.97);
  for (const double deg : {0.0, 22.5, 45.0, 10.0, 67.5, 90.0}) {
    const double a = deg * M_PI / 180.0;
    const Vector2d to = from + 15.0 * Vector2d(std::cos(a), std::sin(a));
    const double d = GridGeodesic(grid, from, to);
    SCOPED_TRACE(std::to_string(deg) + " degrees");
    std::ostringstream key;
    key << "at_" << deg << "_deg_m";
    RecordFigure(key.str(), d);
    // Never shorter than the straight line, and within a cell of it (the
    // 8-connected steps alone would be 8 % long at 22.5 degrees: 16.2 m).
    EXPECT_GE(d, 15.0 - 1e-9);
    EXPECT_LE(d, 15.0 + kRes);
    // Symmetric up to the same cell of slack.
    EXPECT_NEAR(GridGeodesic(grid, to, from), d, kRes);
  }
}

TEST(GridGeodesic, SameCellIsTheStraightDistance) {
  const OccupancyGrid grid = OpenGrid(5.0);
  const Vector2d a(1.01, 1.02), b(1.08, 1.06);  // both in cell (10, 10)
  ASSERT_EQ(grid.CellOf(a), grid.CellOf(b));
  EXPECT_EQ(GridGeodesic(grid, a, b), (b - a).norm());
  EXPECT_EQ(GridGeodesic(grid, b, a), (a - b).norm());
  EXPECT_EQ(GridGeodesic(grid, a, a), 0.0);
  // Neighbouring cells: the straight line too.
  const Vector2d c(1.12, 1.05);
  EXPECT_NEAR(GridGeodesic(grid, a, c), (c - a).norm(), 1e-12);
}

TEST(GridGeodesic, GoesThroughTheGapOfAWallAndIsNeverShorterThanThePolyline) {
  // A wall 0.2 m thick at x in [5, 5.2) across a 10 m square, with a 1 m gap
  // at y in [4, 5). From (2, 8) to (8, 8) the shortest path bends round the
  // gap's upper corners (5, 5) and (5.2, 5).
  OccupancyGrid grid = OpenGrid(10.0);
  Fill(&grid, 5.0, 0.0, 5.2, 4.0);
  Fill(&grid, 5.0, 5.0, 5.2, 10.0);
  const Vector2d from(2.0, 8.0), to(8.0, 8.0);
  const double polyline =
      (Vector2d(5.0, 5.0) - from).norm() + 0.2 + (to - Vector2d(5.2, 5.0)).norm();
  const double d = GridGeodesic(grid, from, to);
  RecordFigure("geodesic_m", d);
  RecordFigure("polyline_m", polyline);
  EXPECT_GE(d, polyline - 1e-6);
  EXPECT_LE(d, polyline + 2 * kRes);
  EXPECT_GT(d, (to - from).norm() + 2.0);  // it did not go through the wall
  // Below the gap the same, round the lower corners (5, 4) and (5.2, 4).
  const Vector2d low_from(2.0, 1.0), low_to(8.0, 1.0);
  const double low =
      (Vector2d(5.0, 4.0) - low_from).norm() + 0.2 + (low_to - Vector2d(5.2, 4.0)).norm();
  const double d_low = GridGeodesic(grid, low_from, low_to);
  EXPECT_GE(d_low, low - 1e-6);
  EXPECT_LE(d_low, low + 2 * kRes);
  // Straight through the gap: no bend at all.
  EXPECT_NEAR(GridGeodesic(grid, {2.0, 4.5}, {8.0, 4.5}), 6.0, kRes);
}

TEST(GridGeodesic, TurnsTheInnerCornerOfAnLCorridor) {
  // An L of 2 m corridors: x in [0, 2) up to y = 10, and y in [0, 2) out to
  // x = 10; the rest is wall. From the top of one arm to the end of the
  // other, round the inner corner (2, 2).
  OccupancyGrid grid = OpenGrid(10.0);
  Fill(&grid, 2.0, 2.0, 10.0, 10.0);
  const Vector2d from(1.0, 9.0), to(9.0, 1.0), corner(2.0, 2.0);
  const double polyline = (corner - from).norm() + (to - corner).norm();  // 14.14 m
  const double d = GridGeodesic(grid, from, to);
  RecordFigure("geodesic_m", d);
  RecordFigure("polyline_m", polyline);
  EXPECT_GE(d, polyline - 1e-6);
  EXPECT_LE(d, polyline + 2 * kRes);
  EXPECT_NEAR(GridGeodesic(grid, to, from), d, 2 * kRes);
  // Unknown cells block like occupied ones.
  OccupancyGrid unknown = OpenGrid(10.0);
  Fill(&unknown, 2.0, 2.0, 10.0, 10.0, OccupancyGrid::kUnknown);
  EXPECT_NEAR(GridGeodesic(unknown, from, to), d, 1e-9);
}

TEST(GridGeodesic, SealedRegionsAndBlockedEndsAreInfinitelyFar) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  OccupancyGrid grid = OpenGrid(10.0);
  // A closed room: walls round [6, 9) x [6, 9), free inside.
  Fill(&grid, 6.0, 6.0, 9.0, 9.0);
  Fill(&grid, 6.3, 6.3, 8.7, 8.7, OccupancyGrid::kFree);
  const Vector2d outside(1.0, 1.0), inside(7.5, 7.5);
  ASSERT_TRUE(grid.FreeAt(inside));
  EXPECT_EQ(GridGeodesic(grid, outside, inside), kInf);
  EXPECT_EQ(GridGeodesic(grid, inside, outside), kInf);
  EXPECT_NEAR(GridGeodesic(grid, inside, {8.0, 8.0}), Vector2d(0.5, 0.5).norm(), kRes);
  // Ends on a wall, on unknown space or off the map.
  EXPECT_EQ(GridGeodesic(grid, outside, {6.1, 7.0}), kInf);
  EXPECT_EQ(GridGeodesic(grid, {6.1, 7.0}, outside), kInf);
  grid.at(20, 20) = OccupancyGrid::kUnknown;
  EXPECT_EQ(GridGeodesic(grid, outside, grid.CellCenter(20, 20)), kInf);
  EXPECT_EQ(GridGeodesic(grid, outside, {-0.5, 1.0}), kInf);
  EXPECT_EQ(GridGeodesic(grid, outside, {1.0, 10.5}), kInf);
  // The same cell, but blocked.
  EXPECT_EQ(GridGeodesic(grid, {6.11, 7.0}, {6.12, 7.0}), kInf);
}

TEST(GridGeodesic, NoCornerIsCutBetweenDiagonalCells) {
  // Two free cells that touch only at a corner: no path.
  OccupancyGrid grid(4, 4, 1.0, Vector2d::Zero(), OccupancyGrid::kOccupied);
  grid.at(1, 1) = OccupancyGrid::kFree;
  grid.at(2, 2) = OccupancyGrid::kFree;
  EXPECT_EQ(GridGeodesic(grid, {1.5, 1.5}, {2.5, 2.5}), std::numeric_limits<double>::infinity());
  // With one side cell free, the diagonal is allowed: round the corner of
  // the free side cell (2, 1), whose corner (2, 2) is on the straight line.
  grid.at(2, 1) = OccupancyGrid::kFree;
  const double d = GridGeodesic(grid, {1.5, 1.5}, {2.5, 2.5});
  EXPECT_GE(d, std::sqrt(2.0) - 1e-9);
  EXPECT_LE(d, 2.0 + 1e-9);  // at worst the two straight steps
}

TEST(GridGeodesic, SimpleMapLiesBetweenTheStraightLineAndTheOfflineRoute) {
  const OccupancyGrid grid =
      LoadMapServerMap(std::string(EVACSIM_SOURCE_DIR) + "/scenes/maps/simple.yaml");
  const Vector2d start(1.5, 13.0), exit(52.0, 36.7);
  const double straight = (exit - start).norm();
  EXPECT_NEAR(straight, 55.78, 0.01);
  const double d = GridGeodesic(grid, start, exit);
  const guidance::OfflineMap map(grid, guidance::OfflineMapParams{});
  const guidance::RouteQuery route = map.Query(start, exit);
  ASSERT_EQ(route.status, guidance::RouteStatus::kOk) << route.message;
  RecordFigure("straight_m", straight);
  RecordFigure("geodesic_m", d);
  RecordFigure("offline_route_m", route.length_m);
  EXPECT_GT(d, straight + 1.0);  // the corridors make it longer
  // The route keeps 0.25 m from the walls and goes through ellipse overlaps:
  // never shorter than the taut path over the raw free cells.
  EXPECT_LE(d, route.length_m);
  EXPECT_GT(d, 0.8 * route.length_m);
}

}  // namespace
}  // namespace evacsim::engine
