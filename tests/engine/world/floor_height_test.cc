#include "engine/world/floor_height.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tests/engine/world/scan_mesh.h"

namespace evacsim::engine {
namespace {

using testing::Bumps;
using testing::ScanBuilder;

// A noisy bumpy floor of 10 x 8 m under a ceiling as large at 3 m, with a
// desk (its top at 0.75 m, no floor seen under it), a block 0.5 m high
// standing in a hole of the floor, and a scan hole 0.6 m across.
struct Room {
  TriangleMesh mesh;
  Eigen::AlignedBox2d bounds{Eigen::Vector2d(-2, -2), Eigen::Vector2d(12, 10)};

  static bool UnderDesk(const Eigen::Vector3d& p) {
    return std::abs(p.x() - 3.0) < 0.8 && std::abs(p.y() - 5.0) < 0.4;
  }
  static bool UnderBlock(const Eigen::Vector3d& p) {
    return p.x() > 7.0 && p.x() < 8.5 && p.y() > 1.0 && p.y() < 2.5;
  }
  static bool InScanHole(const Eigen::Vector3d& p) {
    return (p.head<2>() - Eigen::Vector2d(5.0, 3.0)).norm() < 0.3;
  }

  Room() {
    ScanBuilder b(7, 0.008);
    b.AddFloor(0, 0, 10, 8, 0.1, Bumps, [](const Eigen::Vector3d& p) {
      return !UnderDesk(p) && !UnderBlock(p) && !InScanHole(p);
    });
    b.AddFloor(0, 0, 10, 8, 0.2, [](double, double) { return 3.0; });
    b.AddBox({3.0, 5.0, 0.735}, {0.8, 0.4, 0.015}, 0.0, 0.1, {}, true);
    b.AddBox({7.75, 1.75, 0.25}, {0.75, 0.75, 0.25}, 0.0, 0.1);
    mesh = b.mesh();
  }
};

const Room& TheRoom() {
  static const Room room;
  return room;
}

FloorHeight Estimate(const Room& room) {
  return FloorHeight::Estimate(testing::Triangles(room.mesh), room.bounds, FloorHeightParams());
}

TEST(FloorHeight, TheLevelIsTheFloorNotTheCeilingAsLargeAboveIt) {
  const FloorHeight floor = Estimate(TheRoom());
  EXPECT_NEAR(floor.level(), 0.0, 0.02);
}

TEST(FloorHeight, FollowsTheBumpsWithinTwoCentimetres) {
  const FloorHeight floor = Estimate(TheRoom());
  double worst = 0.0;
  for (double y = 0.3; y < 7.7; y += 0.13) {
    for (double x = 0.3; x < 9.7; x += 0.13) {
      const Eigen::Vector3d p(x, y, 0);
      if (Room::UnderBlock(p)) continue;
      const double f = floor.At({x, y});
      ASSERT_FALSE(std::isnan(f)) << x << ", " << y;
      worst = std::max(worst, std::abs(f - Bumps(x, y)));
    }
  }
  EXPECT_LT(worst, 0.02);
}

TEST(FloorHeight, UnderTheDeskAndInTheScanHoleTheFloorIsFilledNotTheDeskTop) {
  const FloorHeight floor = Estimate(TheRoom());
  for (const Eigen::Vector2d& p :
       {Eigen::Vector2d(3.0, 5.0), Eigen::Vector2d(2.4, 4.8), Eigen::Vector2d(5.0, 3.0)}) {
    EXPECT_NEAR(floor.At(p), Bumps(p.x(), p.y()), 0.02) << p.transpose();
  }
}

TEST(FloorHeight, ABlockHalfAMetreUpIsNeverFloor) {
  const FloorHeight floor = Estimate(TheRoom());
  for (double y = 1.1; y < 2.5; y += 0.1) {
    for (double x = 7.1; x < 8.5; x += 0.1) {
      const double f = floor.At({x, y});
      if (!std::isnan(f)) {
        EXPECT_NEAR(f, Bumps(x, y), 0.03) << x << ", " << y;
      }
    }
  }
}

TEST(FloorHeight, FarFromAnyFloorThereIsNone) {
  const FloorHeight floor = Estimate(TheRoom());
  EXPECT_TRUE(std::isnan(floor.At({-1.5, 4.0})));
  EXPECT_TRUE(std::isnan(floor.At({11.5, 9.5})));
  EXPECT_TRUE(std::isnan(floor.At({50.0, 4.0})));  // outside the bounds
}

TEST(FloorHeight, AFloorOfTwoHugeTrianglesIsKnownEverywhereUnderIt) {
  ScanBuilder b(1, 0.0);
  b.AddQuad({0, 0, 0.3}, {26, 0, 0.3}, {26, 10, 0.3}, {0, 10, 0.3});
  const FloorHeight floor = FloorHeight::Estimate(
      testing::Triangles(b.mesh()),
      Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(26, 10)), FloorHeightParams());
  EXPECT_NEAR(floor.level(), 0.3, 1e-6);
  for (double y = 0.05; y < 10; y += 0.5) {
    for (double x = 0.05; x < 26; x += 0.5) EXPECT_NEAR(floor.At({x, y}), 0.3, 1e-6);
  }
}

TEST(FloorHeight, ValidateNamesTheField) {
  FloorHeightParams p;
  p.tile_m = 0.0;
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tile_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace evacsim::engine
