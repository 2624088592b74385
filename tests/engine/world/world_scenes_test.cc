// The three 2D worlds of the paper (Simple, Maze, Forest): their committed
// maps are exactly what the generators make, their scenes load and route, and
// the maps have the shapes the paper describes.
//
// To regenerate the committed maps after changing a generator on purpose:
//   EVACSIM_WRITE_MAPS=1 build/tests/engine/engine_tests --gtest_filter='WorldScenes.*'
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/maps/map_generators.h"
#include "engine/maps/map_server.h"
#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

namespace fs = std::filesystem;
using guidance::OccupancyGrid;
using testing::ReadText;
using testing::TempDir;

const fs::path kScenes = fs::path(EVACSIM_SOURCE_DIR) / "scenes";

struct World {
  const char* name;
  std::function<OccupancyGrid()> generate;  // seed 1, the paper's 54 x 54 m
};

const std::vector<World>& Worlds() {
  static const std::vector<World> worlds = {
      {"simple", [] { return GenerateSimple(1); }},
      {"maze", [] { return GenerateMaze(1); }},
      {"forest", [] { return GenerateForest(1); }},
  };
  return worlds;
}

TEST(WorldScenes, CommittedMapsAreTheGeneratorsOutput) {
  const bool write = std::getenv("EVACSIM_WRITE_MAPS") != nullptr;
  for (const World& world : Worlds()) {
    SCOPED_TRACE(world.name);
    const OccupancyGrid grid = world.generate();
    const std::string name = world.name;
    if (write) WritePgmMap(grid, kScenes / "maps" / (name + ".yaml"));
    const TempDir dir;
    WritePgmMap(grid, dir / (name + ".yaml"));
    for (const std::string ext : {".yaml", ".pgm"}) {
      const fs::path committed = kScenes / "maps" / (name + ext);
      ASSERT_TRUE(fs::exists(committed)) << committed;
      EXPECT_TRUE(ReadText(committed) == ReadText(dir / (name + ext)))
          << committed << " differs from the generator's output";
    }
    const OccupancyGrid loaded = LoadMapServerMap(kScenes / "maps" / (name + ".yaml"));
    EXPECT_EQ(loaded.width, 540);
    EXPECT_EQ(loaded.height, 540);
    EXPECT_TRUE(loaded.cells == grid.cells);
  }
}

TEST(WorldScenes, ScenesLoadAndRoute) {
  for (const World& world : Worlds()) {
    SCOPED_TRACE(world.name);
    const Scene scene = LoadScene(kScenes / (std::string(world.name) + ".yaml"));
    EXPECT_EQ(scene.world.kind, WorldKind::kMap);
    EXPECT_EQ(scene.world.map, "maps/" + std::string(world.name) + ".yaml");
    EXPECT_EQ(scene.guidance.method, GuidanceMethod::kContext);
    EXPECT_EQ(scene.sim.seed, 1u);
    // The UAV 1.5 m ahead of the person, facing the same way.
    const Eigen::Vector2d ahead(std::cos(scene.human_start.yaw), std::sin(scene.human_start.yaw));
    EXPECT_NEAR((scene.uav_start.position - scene.human_start.position - 1.5 * ahead).norm(), 0.0,
                1e-9);
    EXPECT_EQ(scene.uav_start.yaw, scene.human_start.yaw);
    EXPECT_GE((scene.goal - scene.human_start.position).norm(), 40.0);
    const TrialSetup setup = MakeTrialSetup(scene);
    EXPECT_FALSE(setup.route.ellipses.empty());
    EXPECT_FALSE(setup.route.waypoints.empty());
    ASSERT_NE(setup.map, nullptr);
  }
}

// The 4-connected regions of the cells for which `keep` holds, as region
// sizes.
std::vector<int> Regions(const OccupancyGrid& grid, const std::function<bool(int, int)>& keep) {
  std::vector<int> label(grid.cells.size(), -1), sizes;
  for (int y0 = 0; y0 < grid.height; ++y0) {
    for (int x0 = 0; x0 < grid.width; ++x0) {
      if (label[y0 * grid.width + x0] >= 0 || !keep(x0, y0)) continue;
      sizes.push_back(0);
      std::vector<std::pair<int, int>> stack{{x0, y0}};
      label[y0 * grid.width + x0] = int(sizes.size()) - 1;
      while (!stack.empty()) {
        const auto [x, y] = stack.back();
        stack.pop_back();
        ++sizes.back();
        const int next[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
        for (const auto& p : next) {
          if (!grid.InBounds(p[0], p[1]) || !keep(p[0], p[1])) continue;
          int& l = label[p[1] * grid.width + p[0]];
          if (l < 0) l = label[y0 * grid.width + x0], stack.emplace_back(p[0], p[1]);
        }
      }
    }
  }
  return sizes;
}

// Whether the (2h+1)-cell square around (x, y) is all free.
std::function<bool(int, int)> Clear(const OccupancyGrid& grid, int h) {
  // Summed free cells, (w+1) x (h+1), for O(1) box counts.
  auto sum = std::make_shared<std::vector<int>>(std::size_t(grid.width + 1) * (grid.height + 1));
  const int w1 = grid.width + 1;
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      (*sum)[(y + 1) * w1 + x + 1] =
          grid.Free(x, y) + (*sum)[y * w1 + x + 1] + (*sum)[(y + 1) * w1 + x] - (*sum)[y * w1 + x];
    }
  }
  return [&grid, sum, w1, h](int x, int y) {
    const int x0 = x - h, y0 = y - h, x1 = x + h + 1, y1 = y + h + 1;
    if (x0 < 0 || y0 < 0 || x1 > grid.width || y1 > grid.height) return false;
    const auto& s = *sum;
    return s[y1 * w1 + x1] - s[y0 * w1 + x1] - s[y1 * w1 + x0] + s[y0 * w1 + x0] ==
           (2 * h + 1) * (2 * h + 1);
  };
}

bool BorderIsOccupied(const OccupancyGrid& grid) {
  for (int k = 0; k < grid.width; ++k) {
    for (const int b : {0, 1, 2}) {
      if (grid.at(k, b) != OccupancyGrid::kOccupied ||
          grid.at(k, grid.height - 1 - b) != OccupancyGrid::kOccupied ||
          grid.at(b, k) != OccupancyGrid::kOccupied ||
          grid.at(grid.width - 1 - b, k) != OccupancyGrid::kOccupied) {
        return false;
      }
    }
  }
  return true;
}

TEST(WorldScenes, GeneratorsAreDeterministicAndConnected) {
  for (const std::uint64_t seed : {1, 2, 3, 99}) {
    SCOPED_TRACE(seed);
    const OccupancyGrid simple = GenerateSimple(seed), forest = GenerateForest(seed);
    EXPECT_TRUE(simple.cells == GenerateSimple(seed).cells);
    EXPECT_TRUE(forest.cells == GenerateForest(seed).cells);
    EXPECT_FALSE(simple.cells == GenerateSimple(seed + 1).cells);
    EXPECT_FALSE(forest.cells == GenerateForest(seed + 1).cells);
    for (const OccupancyGrid* grid : {&simple, &forest}) {
      EXPECT_EQ(grid->width, 540);
      EXPECT_EQ(grid->height, 540);
      EXPECT_EQ(grid->origin, Eigen::Vector2d::Zero());
      EXPECT_TRUE(FreeSpaceIsConnected(*grid));
      EXPECT_EQ(Regions(*grid, [&](int x, int y) { return grid->Free(x, y); }).size(), 1u);
      EXPECT_TRUE(BorderIsOccupied(*grid));  // the outer wall, 0.3 m
      EXPECT_EQ(std::count(grid->cells.begin(), grid->cells.end(), OccupancyGrid::kUnknown), 0);
    }
  }
  EXPECT_TRUE(FreeSpaceIsConnected(GenerateMaze(1)));
  EXPECT_TRUE(FreeSpaceIsConnected(GenerateSimple(5, 30.0, 0.2)));
  EXPECT_TRUE(FreeSpaceIsConnected(GenerateForest(5, 12.0, 0.05)));
}

TEST(WorldScenes, FreeSpaceIsConnectedSeesASplit) {
  OccupancyGrid grid(9, 5, 0.1, Eigen::Vector2d::Zero(), OccupancyGrid::kFree);
  EXPECT_TRUE(FreeSpaceIsConnected(grid));
  for (int y = 0; y < 5; ++y) grid.at(4, y) = OccupancyGrid::kOccupied;
  EXPECT_FALSE(FreeSpaceIsConnected(grid));
  grid.at(4, 2) = OccupancyGrid::kFree;
  EXPECT_TRUE(FreeSpaceIsConnected(grid));
  grid.at(3, 1) = grid.at(3, 3) = grid.at(3, 2) = OccupancyGrid::kOccupied;
  grid.at(3, 2) = OccupancyGrid::kFree;
  grid.at(5, 1) = grid.at(5, 2) = grid.at(5, 3) = OccupancyGrid::kOccupied;
  EXPECT_FALSE(FreeSpaceIsConnected(grid));  // a free cell only diagonally joined
  EXPECT_FALSE(FreeSpaceIsConnected(
      OccupancyGrid(3, 3, 0.1, Eigen::Vector2d::Zero(), OccupancyGrid::kOccupied)));
}

TEST(WorldScenes, ForestHasManyObstaclesOfDifferentSizes) {
  for (const std::uint64_t seed : {1, 2}) {
    SCOPED_TRACE(seed);
    const OccupancyGrid forest = GenerateForest(seed);
    std::vector<int> obstacles =
        Regions(forest, [&](int x, int y) { return forest.at(x, y) == OccupancyGrid::kOccupied; });
    // The largest region is the outer wall; the rest are the obstacles.
    std::sort(obstacles.begin(), obstacles.end());
    ASSERT_GE(obstacles.size(), 2u);
    EXPECT_EQ(obstacles.back(), 4 * (540 - 3) * 3);
    obstacles.pop_back();
    EXPECT_GE(obstacles.size(), 50u);
    EXPECT_LE(obstacles.front(), 60);  // under 0.6 m^2 ...
    EXPECT_GE(obstacles.back(), 600);  // ... to over 6 m^2
    // No narrow gaps: a 1.2 m square fits everywhere it reaches, in one piece.
    EXPECT_EQ(Regions(forest, Clear(forest, 6)).size(), 1u);
  }
}

TEST(WorldScenes, SimpleHasCorridorsAndRoomsBehindDoors) {
  for (const std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE(seed);
    const OccupancyGrid simple = GenerateSimple(seed);
    // Where a 1.5 m square fits: corridors (3 m) and rooms (>= 4 m), but not
    // doors (1.2 m). So the corridors are one region and each room another.
    std::vector<int> regions = Regions(simple, Clear(simple, 7));
    std::sort(regions.begin(), regions.end());
    ASSERT_GE(regions.size(), 10u);  // the corridors and at least 9 rooms
    // Every region holds a 3 m x 3 m square of free space: no slivers.
    EXPECT_GE(regions.front(), 16 * 16);
    // With a 1 m square the doors let it through: all one region again.
    EXPECT_EQ(Regions(simple, Clear(simple, 4)).size(), 1u);
    // The corridor region is long: > 100 m of 3 m corridor, minus the 1.5 m
    // square's margins.
    EXPECT_GT(regions.back(), 100 * 10 * (30 - 14));
  }
}

TEST(WorldScenes, NewGeneratorsRejectBadArguments) {
  EXPECT_THROW(GenerateSimple(1, 54, 0), std::invalid_argument);
  EXPECT_THROW(GenerateSimple(1, 20), std::invalid_argument);
  EXPECT_THROW(GenerateSimple(1, std::nan("")), std::invalid_argument);
  EXPECT_THROW(GenerateForest(1, 54, -1), std::invalid_argument);
  EXPECT_THROW(GenerateForest(1, 5), std::invalid_argument);
  EXPECT_THROW(GenerateForest(1, 1e6), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
