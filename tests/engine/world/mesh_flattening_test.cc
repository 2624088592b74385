#include "engine/world/mesh_flattening.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "tests/engine/world/scan_mesh.h"

namespace evacsim::engine {
namespace {

using guidance::OccupancyGrid;
using testing::Bumps;
using testing::ScanBuilder;

constexpr double kNoiseM = 0.008;  // each vertex's sigma, clamped to 1.6 cm

// A scanned floor of two rooms, 12 x 8 m, on a bumpy floor:
//  - outer walls 0.1 (west), 0.2 (south), 0.3 (east) and 0.15 m (north) thick;
//  - wall A at x = 6 (0.2 m) with a doorway at y in [2, 2.9] under a lintel
//    from 2.1 m, and a full-height slot 0.2 m wide at y in [6.05, 6.25]
//    (off the cell boundaries, so that the rasterisation alone leaves a row
//    of cells open in it);
//  - wall B, 0.1 m thick and skew, from (0, 3.8) to (5.9, 4.4) splitting the
//    west half into a south and a north room, with a 0.25 m window in it;
//  - in the east room a ceiling at 3 m, a desk (top at 0.75 m, no floor
//    seen under it), a step 0.5 m up, and a void (no floor, its pit walls
//    going down).
// The north-west room is closed: its only ways out are the window and the slot.
struct Building {
  static bool InVoid(const Eigen::Vector3d& p) {
    return p.x() > 8.5 && p.x() < 11.0 && p.y() > 3.5 && p.y() < 5.0;
  }
  static bool UnderDesk(const Eigen::Vector3d& p) {
    return std::abs(p.x() - 8.5) < 0.8 && std::abs(p.y() - 6.5) < 0.4;
  }
  static bool OnStep(const Eigen::Vector3d& p) { return p.x() > 10.5 && p.y() < 2.0; }

  TriangleMesh mesh;
  FlatMap map;

  Building() {
    ScanBuilder b(42, kNoiseM);
    AddFloorAndVoid(&b);
    AddWalls(&b);
    b.AddFloor(6, 0, 12, 8, 0.2, [](double, double) { return 3.0; });  // the ceiling
    AddDesk(&b);
    b.AddBox({11.25, 1.0, 0.225}, {0.75, 1.0, 0.275}, 0.0, 0.1);  // the step
    mesh = b.mesh();
    FlattenParams params;
    params.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(-1, -1), Eigen::Vector2d(13.3, 9.2));
    map = FlattenMesh(mesh, {}, params);
  }

  static void AddFloorAndVoid(ScanBuilder* b) {
    b->AddFloor(0, 0, 12, 8, 0.1, Bumps, [](const Eigen::Vector3d& p) {
      const bool scan_hole = (p.head<2>() - Eigen::Vector2d(3.0, 1.5)).norm() < 0.15;
      return !InVoid(p) && !UnderDesk(p) && !OnStep(p) && !scan_hole;
    });
    const auto pit = [b](double x0, double y0, double x1, double y1) {
      b->AddSurface(
          [=](double u, double v) {
            return Eigen::Vector3d(x0 + u * (x1 - x0), y0 + u * (y1 - y0), -2.0 * v);
          },
          25, 10);
    };
    pit(8.5, 3.5, 11.0, 3.5);
    pit(8.5, 5.0, 11.0, 5.0);
    pit(8.5, 3.5, 8.5, 5.0);
    pit(11.0, 3.5, 11.0, 5.0);
  }

  static void AddWalls(ScanBuilder* b) {
    const double z0 = -0.05, h = 3.05, step = 0.1;
    b->AddWall(-0.05, 0, -0.05, 8, 0.1, z0, h, step);
    b->AddWall(0, -0.1, 12, -0.1, 0.2, z0, h, step);
    b->AddWall(12.15, 0, 12.15, 8, 0.3, z0, h, step);
    b->AddWall(0, 8.075, 12, 8.075, 0.15, z0, h, step);
    // Wall A in three pieces and the lintel, so that its ends are faces.
    b->AddWall(6, 0, 6, 1.9, 0.2, z0, h, step);
    b->AddWall(6, 3.0, 6, 5.95, 0.2, z0, h, step);
    b->AddWall(6, 6.35, 6, 8, 0.2, z0, h, step);
    b->AddBox({6, 2.45, 2.55}, {0.1, 0.45, 0.45}, 0.0, step, {}, true);
    // Wall B with its window, 0.25 m wide from 0.6 m to 1.5 m up.
    b->AddWall(0, 3.8, 5.9, 4.4, 0.1, z0, h, step, [](const Eigen::Vector3d& p) {
      return !(p.x() > -1.0 && p.x() < -0.75 && p.z() > -0.925 && p.z() < -0.025);
    });
  }

  static void AddDesk(ScanBuilder* b) {
    b->AddBox({8.5, 6.5, 0.735}, {0.8, 0.4, 0.015}, 0.0, 0.1, {}, true);
    for (const double dx : {-0.75, 0.75}) {
      for (const double dy : {-0.35, 0.35}) {
        b->AddBox({8.5 + dx, 6.5 + dy, 0.36}, {0.025, 0.025, 0.36}, 0.0, 0.05);
      }
    }
  }

  OccupancyGrid::Cell At(double x, double y) const {
    const Eigen::Vector2i c = map.grid.CellOf({x, y});
    return OccupancyGrid::Cell(map.grid.at(c.x(), c.y()));
  }
};

const Building& TheBuilding() {
  static const Building building;
  return building;
}

// The labels of the free cells' 8-connected components (0: not free).
cv::Mat FreeComponents(const OccupancyGrid& grid) {
  cv::Mat free(grid.height, grid.width, CV_8U);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) free.at<uchar>(y, x) = grid.Free(x, y) ? 1 : 0;
  }
  cv::Mat labels;
  cv::connectedComponents(free, labels, 8, CV_32S);
  return labels;
}

int Label(const cv::Mat& labels, const OccupancyGrid& grid, double x, double y) {
  const Eigen::Vector2i c = grid.CellOf({x, y});
  return labels.at<int>(c.y(), c.x());
}

// Whether the segment from a to b passes over an occupied cell, sampled
// every centimetre.
bool CrossesOccupied(const OccupancyGrid& grid, const Eigen::Vector2d& a,
                     const Eigen::Vector2d& b) {
  const int n = int((b - a).norm() / 0.01) + 1;
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2i c = grid.CellOf(a + (b - a) * double(i) / n);
    if (grid.InBounds(c.x(), c.y()) && grid.at(c.x(), c.y()) == OccupancyGrid::kOccupied) {
      return true;
    }
  }
  return false;
}

TEST(FlattenMesh, TheScanHasTheSizeOfAScan) {
  EXPECT_GT(TheBuilding().mesh.triangles.size(), 60000u);
  EXPECT_EQ(TheBuilding().map.dropped_degenerate, 0);
}

TEST(FlattenMesh, TheGridCoversTheBoundsAtTheCellSize) {
  const OccupancyGrid& g = TheBuilding().map.grid;
  EXPECT_EQ(g.width, 143);
  EXPECT_EQ(g.height, 102);
  EXPECT_DOUBLE_EQ(g.resolution, 0.1);
  EXPECT_EQ(g.origin, Eigen::Vector2d(-1, -1));
  EXPECT_EQ(TheBuilding().map.floor_z.size(), g.cells.size());
}

TEST(FlattenMesh, WallsOfEveryThicknessAreOccupiedAlongTheirLength) {
  const Building& b = TheBuilding();
  for (double t = 0.1; t < 7.9; t += 0.05) {
    EXPECT_EQ(b.At(-0.05, t), OccupancyGrid::kOccupied) << "west " << t;
    EXPECT_EQ(b.At(12.15, t), OccupancyGrid::kOccupied) << "east " << t;
    if (t < 1.9 || (t > 3.0 && t < 5.95) || t > 6.35) {
      EXPECT_EQ(b.At(6.0, t), OccupancyGrid::kOccupied) << "wall A " << t;
    }
  }
  for (double t = 0.1; t < 11.9; t += 0.05) {
    EXPECT_EQ(b.At(t, -0.1), OccupancyGrid::kOccupied) << "south " << t;
    EXPECT_EQ(b.At(t, 8.075), OccupancyGrid::kOccupied) << "north " << t;
  }
  for (double t = 0.0; t <= 1.0; t += 0.01) {
    const Eigen::Vector2d p = Eigen::Vector2d(0, 3.8) + t * Eigen::Vector2d(5.9, 0.6);
    EXPECT_EQ(b.At(p.x(), p.y()), OccupancyGrid::kOccupied) << "wall B " << t;
  }
}

TEST(FlattenMesh, EveryStraightLineAcrossAClosedWallCrossesAnOccupiedCell) {
  const Building& b = TheBuilding();
  for (const double angle : {0.0, 0.3, 0.785, -0.785, -1.2}) {
    const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
    for (double y = 0.4; y < 7.6; y += 0.037) {
      if (y > 1.3 && y < 3.6) continue;  // the doorway
      const Eigen::Vector2d mid(6.0, y);
      EXPECT_TRUE(CrossesOccupied(b.map.grid, mid - 0.4 * d, mid + 0.4 * d))
          << "wall A at " << y << ", angle " << angle;
    }
    for (double t = 0.05; t < 0.95; t += 0.007) {
      const Eigen::Vector2d mid = Eigen::Vector2d(0, 3.8) + t * Eigen::Vector2d(5.9, 0.6);
      const Eigen::Vector2d across = Eigen::Rotation2Dd(angle) * Eigen::Vector2d(-0.1, 1.0);
      EXPECT_TRUE(CrossesOccupied(b.map.grid, mid - 0.3 * across, mid + 0.3 * across))
          << "wall B at " << t << ", angle " << angle;
    }
  }
}

TEST(FlattenMesh, TheDoorwayIsFreeAndJoinsTheTwoSidesTheSlotAndTheWindowAreClosed) {
  const Building& b = TheBuilding();
  EXPECT_EQ(b.At(6.0, 2.45), OccupancyGrid::kFree);
  EXPECT_EQ(b.At(6.0, 6.15), OccupancyGrid::kOccupied);                           // the slot
  EXPECT_EQ(b.At(0.0 + 5.9 * 0.36, 3.8 + 0.6 * 0.36), OccupancyGrid::kOccupied);  // the window
  const cv::Mat labels = FreeComponents(b.map.grid);
  const int south_west = Label(labels, b.map.grid, 3.0, 2.0);
  const int north_west = Label(labels, b.map.grid, 3.0, 6.0);
  const int east = Label(labels, b.map.grid, 7.5, 2.0);
  ASSERT_NE(south_west, 0);
  ASSERT_NE(north_west, 0);
  EXPECT_EQ(south_west, east);        // through the doorway
  EXPECT_NE(north_west, south_west);  // wall B with its window
  EXPECT_NE(north_west, east);        // wall A with its slot
}

TEST(FlattenMesh, FloorAndCeilingAreNotObstaclesTheFloorsScanHoleIsFloor) {
  const Building& b = TheBuilding();
  for (double y = 0.5; y < 3.0; y += 0.1) {
    for (double x = 6.5; x < 10.0; x += 0.1) {
      EXPECT_EQ(b.At(x, y), OccupancyGrid::kFree) << x << ", " << y;  // under the ceiling
    }
  }
  for (double y = 0.5; y < 3.3; y += 0.1) {
    for (double x = 0.5; x < 5.5; x += 0.1)
      EXPECT_EQ(b.At(x, y), OccupancyGrid::kFree) << x << ", " << y;
  }
}

TEST(FlattenMesh, TheFloorEstimateFollowsTheBumpsAndIgnoresTheDeskTop) {
  const Building& b = TheBuilding();
  const OccupancyGrid& g = b.map.grid;
  double worst = 0.0;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (g.at(x, y) != OccupancyGrid::kFree) continue;
      const Eigen::Vector2d c = g.CellCenter(x, y);
      worst = std::max(worst,
                       std::abs(b.map.floor_z[std::size_t(y) * g.width + x] - Bumps(c.x(), c.y())));
    }
  }
  EXPECT_LT(worst, 0.02);
  EXPECT_NEAR(b.map.FloorAt({8.5, 6.5}), Bumps(8.5, 6.5), 0.02);  // under the desk
  EXPECT_EQ(b.At(8.5, 6.5), OccupancyGrid::kOccupied);
  EXPECT_EQ(b.At(7.9, 6.2), OccupancyGrid::kOccupied);
}

TEST(FlattenMesh, TheVoidAndTheOutsideAreUnknownTheStepIsNoFloorToStandOn) {
  const Building& b = TheBuilding();
  for (double y = 3.7; y < 4.8; y += 0.1) {
    for (double x = 8.7; x < 10.8; x += 0.1) {
      EXPECT_EQ(b.At(x, y), OccupancyGrid::kUnknown) << x << ", " << y;
      const Eigen::Vector2i c = b.map.grid.CellOf({x, y});
      EXPECT_TRUE(std::isnan(b.map.floor_z[std::size_t(c.y()) * b.map.grid.width + c.x()]));
    }
  }
  EXPECT_EQ(b.At(-0.6, 4.0), OccupancyGrid::kUnknown);
  EXPECT_EQ(b.At(13.0, 4.0), OccupancyGrid::kUnknown);
  for (double y = 0.1; y < 1.9; y += 0.1) {
    for (double x = 10.6; x < 11.9; x += 0.1)
      EXPECT_NE(b.At(x, y), OccupancyGrid::kFree) << x << ", " << y;
  }
  EXPECT_EQ(b.At(10.2, 1.0), OccupancyGrid::kFree);
}

// A CAD room 26 x 10 m: floor, walls and an interior wall of two triangles
// per face, the interior one a single plane of no thickness.
TEST(FlattenMesh, AHugeTriangleRoomFlattensToWallsToo) {
  ScanBuilder b(3, 0.0);
  b.AddQuad({0, 0, 0}, {26, 0, 0}, {26, 10, 0}, {0, 10, 0});
  b.AddWall(0, -0.1, 26, -0.1, 0.2, 0, 3, 100.0);
  b.AddWall(0, 10.1, 26, 10.1, 0.2, 0, 3, 100.0);
  b.AddWall(-0.1, 0, -0.1, 10, 0.2, 0, 3, 100.0);
  b.AddWall(26.1, 0, 26.1, 10, 0.2, 0, 3, 100.0);
  b.AddQuad({13, 0, 0}, {13.5, 10, 0}, {13.5, 10, 3}, {13, 0, 3});  // skew, no thickness
  ASSERT_LE(b.mesh().triangles.size(), 2u + 4 * 10 + 2);
  const FlatMap map = FlattenMesh(b.mesh(), {}, FlattenParams());
  const OccupancyGrid& g = map.grid;
  const auto at = [&](double x, double y) {
    const Eigen::Vector2i c = g.CellOf({x, y});
    return g.at(std::clamp(c.x(), 0, g.width - 1), std::clamp(c.y(), 0, g.height - 1));
  };
  for (double t = 0.0; t <= 26.0; t += 0.05) {
    EXPECT_EQ(at(t, -0.1), OccupancyGrid::kOccupied) << t;
    EXPECT_EQ(at(t, 10.1), OccupancyGrid::kOccupied) << t;
  }
  for (double t = 0.0; t <= 10.0; t += 0.05) {
    EXPECT_EQ(at(-0.1, t), OccupancyGrid::kOccupied) << t;
    EXPECT_EQ(at(13 + 0.05 * t, t), OccupancyGrid::kOccupied) << t;
  }
  EXPECT_EQ(at(6.5, 5.0), OccupancyGrid::kFree);
  EXPECT_EQ(at(20.0, 5.0), OccupancyGrid::kFree);
  const cv::Mat labels = FreeComponents(g);
  EXPECT_NE(Label(labels, g, 6.5, 5.0), Label(labels, g, 20.0, 5.0));
  EXPECT_NEAR(map.FloorAt({20.0, 5.0}), 0.0, 1e-6);
}

// A flat CAD floor of 6 x 6 m.
ScanBuilder FlatFloor() {
  ScanBuilder b(5, 0.0);
  b.AddQuad({0, 0, 0}, {6, 0, 0}, {6, 6, 0}, {0, 6, 0});
  return b;
}

TEST(FlattenMesh, ARotatedFurnitureBoxMarksItsFootprintAndOneAboveTheBandNothing) {
  FurnitureBox box;
  box.center = {3.0, 3.0, 0.4};
  box.half_extents = {0.8, 0.3, 0.4};
  box.yaw = M_PI / 6;
  FurnitureBox lamp;  // hanging from 2.2 m
  lamp.center = {1.0, 1.0, 2.5};
  lamp.half_extents = {0.3, 0.3, 0.3};
  const FlatMap map = FlattenMesh(FlatFloor().mesh(), {box, lamp}, FlattenParams());
  const OccupancyGrid& g = map.grid;
  const Eigen::Rotation2Dd to_box(-box.yaw);
  int inside = 0;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Eigen::Vector2d local = to_box * (g.CellCenter(x, y) - box.center.head<2>());
      const Eigen::Vector2d out = local.cwiseAbs() - box.half_extents.head<2>();
      if (out.maxCoeff() < 0.0) {
        EXPECT_EQ(g.at(x, y), OccupancyGrid::kOccupied) << x << ", " << y;
        ++inside;
      } else if (out.maxCoeff() > 0.2) {
        EXPECT_EQ(g.at(x, y), OccupancyGrid::kFree) << x << ", " << y;
      }
    }
  }
  EXPECT_GT(inside, 85);  // 1.6 x 0.6 m
}

TEST(FlattenMesh, ADoorwayOfPointEightMetresStaysOpenObstaclesPointSixApartStaySeparate) {
  ScanBuilder b = FlatFloor();
  b.AddWall(3.03, 0, 3.03, 2.47, 0.2, 0, 3, 100.0);  // the doorway at y in [2.57, 3.37]
  b.AddWall(3.03, 3.47, 3.03, 6, 0.2, 0, 3, 100.0);
  FurnitureBox left, right;
  left.center = {1.0, 1.5, 0.4};
  left.half_extents = {0.3, 0.3, 0.4};
  right = left;
  right.center.x() = 1.0 + 0.6 + 0.6;
  const FlatMap map = FlattenMesh(b.mesh(), {left, right}, FlattenParams());
  const OccupancyGrid& g = map.grid;
  for (double y = 2.7; y < 3.25; y += 0.05) EXPECT_TRUE(g.FreeAt({3.03, y})) << y;
  for (double x = 1.45; x < 1.76; x += 0.05) EXPECT_TRUE(g.FreeAt({x, 1.5})) << x;
  const cv::Mat labels = FreeComponents(g);
  EXPECT_EQ(Label(labels, g, 1.0, 4.0), Label(labels, g, 5.0, 4.0));
}

TEST(FlattenMesh, DegenerateAndNonFiniteTrianglesAreDroppedAndCounted) {
  ScanBuilder b = FlatFloor();
  TriangleMesh mesh = b.mesh();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int n = int(mesh.vertices.size());
  mesh.vertices.push_back(Eigen::Vector3f(1, 1, 1));
  mesh.vertices.push_back(Eigen::Vector3f(2, 2, 1));
  mesh.vertices.push_back(Eigen::Vector3f(3, 3, 1));  // collinear with the two before
  mesh.vertices.push_back(Eigen::Vector3f(nan, 1, 1));
  mesh.triangles.push_back({n, n, n + 1});      // a repeated vertex
  mesh.triangles.push_back({n, n + 1, n + 2});  // collinear
  mesh.triangles.push_back({n, n + 1, n + 3});  // NaN
  mesh.triangles.push_back({n, n + 1, n + 9});  // no such vertex
  const FlatMap map = FlattenMesh(mesh, {}, FlattenParams());
  EXPECT_EQ(map.dropped_degenerate, 4);
  EXPECT_EQ(map.grid.width, 60);
  EXPECT_EQ(map.grid.cells, FlattenMesh(b.mesh(), {}, FlattenParams()).grid.cells);
}

TEST(FlattenMesh, AGridOverTheLimitThrowsLengthErrorNamingTheLimitAndTheSize) {
  FlattenParams p;
  p.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(20000, 20000));
  try {
    FlattenMesh(FlatFloor().mesh(), {}, p);
    FAIL() << "no throw";
  } catch (const std::length_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("100000000"), std::string::npos) << what;
    EXPECT_NE(what.find("40000000000"), std::string::npos) << what;
  }
}

TEST(FlattenMesh, ValidateNamesTheField) {
  FlattenParams p;
  p.cell_m = 0.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = FlattenParams();
  p.band_high_m = 0.05;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("band_high_m"), std::string::npos);
  }
  EXPECT_THROW(FlattenMesh(TriangleMesh(), {}, FlattenParams()), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
