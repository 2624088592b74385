#include "engine/world/grid_world.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "engine/maps/map_server.h"
#include "guidance/mapping/offline_map.h"
#include "tests/shared_data.h"

namespace evacsim::engine {
namespace {

using guidance::OccupancyGrid;

// 10 x 10 m at 0.1 m, free, with a wall at x in [4.9, 5.1) from y = 0 to 6.
OccupancyGrid Walled() {
  OccupancyGrid g(100, 100, 0.1, Eigen::Vector2d::Zero());
  for (int y = 0; y < 60; ++y) {
    for (int x = 49; x < 51; ++x) g.at(x, y) = OccupancyGrid::kOccupied;
  }
  return g;
}

// Every cell centre the segment passes within a hair of, by dense sampling:
// the reference for the ray cast.
bool SampledSight(const OccupancyGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int n = 4000;
  for (int i = 0; i <= n; ++i) {
    if (!g.FreeAt(a + (b - a) * (double(i) / n))) return false;
  }
  return true;
}

TEST(GridWorld, WallBlocksSightAndTheGapAboveDoesNot) {
  const OccupancyGrid g = Walled();
  GridWorld world(g, std::vector<bool>(g.cells.size(), false));
  EXPECT_FALSE(world.LineOfSight({2.0, 3.0}, {8.0, 3.0}));
  EXPECT_TRUE(world.LineOfSight({2.0, 8.0}, {8.0, 8.0}));
  EXPECT_FALSE(world.LineOfSight({8.0, 3.0}, {2.0, 3.0}));  // symmetric
  EXPECT_TRUE(world.LineOfSight({2.0, 2.0}, {2.0, 2.0}));
  EXPECT_FALSE(world.IsFree({5.0, 1.0}));
  EXPECT_TRUE(world.IsFree({5.0, 7.0}));
}

TEST(GridWorld, RayCastAgreesWithDenseSamplingOnRandomSegments) {
  const OccupancyGrid g = Walled();
  GridWorld world(g, std::vector<bool>(g.cells.size(), false));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.05, 9.95);
  int disagree = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d a(u(rng), u(rng)), b(u(rng), u(rng));
    disagree += world.LineOfSight(a, b) != SampledSight(g, a, b);
  }
  // Sampling can miss a cell corner the ray only grazes; a handful at most.
  EXPECT_LE(disagree, 4);
}

TEST(GridWorld, UavCollidesOnTheInflatedMapAndOutside) {
  const OccupancyGrid g = Walled();
  const guidance::OfflineMap map(g, guidance::OfflineMapParams{});
  GridWorld world(g, map.blocked());
  EXPECT_TRUE(world.UavCollides({4.8, 3.0}));   // 0.1 m from the wall: within the radius
  EXPECT_FALSE(world.UavCollides({4.0, 3.0}));  // 0.9 m away
  EXPECT_TRUE(world.UavCollides({-1.0, 3.0}));  // outside the map
  EXPECT_THROW(GridWorld(g, std::vector<bool>(3, false)), std::invalid_argument);
}

// On the real depot map, from ../shared/data (skipped without it).
TEST(GridWorldSharedData, DepotSightIsBlockedByItsShelves) {
  const std::filesystem::path depot = evacsim::testing::SharedData("maps/depot.yaml");
  EVACSIM_REQUIRE_SHARED_DATA(depot);
  const OccupancyGrid g = LoadMapServerMap(depot);
  GridWorld world(g, std::vector<bool>(g.cells.size(), false));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.05, 30.15), uy(0.05, 15.3);
  int blocked = 0, clear = 0, disagree = 0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d a(ux(rng), uy(rng)), b(ux(rng), uy(rng));
    if (!g.FreeAt(a) || !g.FreeAt(b)) continue;
    const bool sight = world.LineOfSight(a, b);
    (sight ? clear : blocked)++;
    disagree += sight != SampledSight(g, a, b);
  }
  EXPECT_GT(blocked, 20);
  EXPECT_GT(clear, 20);
  EXPECT_LE(disagree, 3);
}

}  // namespace
}  // namespace evacsim::engine
