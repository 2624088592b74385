#include "engine/maps/map_generators.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/maps/map_server.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

namespace fs = std::filesystem;
using guidance::OccupancyGrid;
using ::testing::ElementsAre;
using testing::ListDir;
using testing::ReadText;
using ::testing::StartsWith;
using testing::TempDir;

struct MazeArgs {
  double size_m = 54.0, resolution = 0.1, corridor_m = 3.0, wall_m = 0.3;
};

// The lattice as map_generators.h documents it, in cells.
struct Layout {
  int size, corridor, wall, pitch, n, offset;
  explicit Layout(const MazeArgs& a)
      : size(int(std::lround(a.size_m / a.resolution))),
        corridor(std::max(1, int(std::lround(a.corridor_m / a.resolution)))),
        wall(std::max(1, int(std::lround(a.wall_m / a.resolution)))),
        pitch(corridor + wall),
        n((size - wall) / pitch),
        offset((size - (n * pitch + wall)) / 2) {}
  int Start(int i) const { return offset + wall + i * pitch; }
};

OccupancyGrid Maze(std::uint64_t seed, const MazeArgs& a = {}) {
  return GenerateMaze(seed, a.size_m, a.resolution, a.corridor_m, a.wall_m);
}

// Whether every cell of [x0, x1) x [y0, y1) is `value`.
bool All(const OccupancyGrid& grid, int x0, int y0, int x1, int y1, std::uint8_t value) {
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      if (grid.at(x, y) != value) return false;
    }
  }
  return true;
}

// The openings of lattice cell (i, j) to +x, +y, -x, -y, checked to be
// either fully open or fully walled.
std::vector<bool> Openings(const OccupancyGrid& grid, const Layout& l, int i, int j) {
  std::vector<bool> open(4, false);
  const int x = l.Start(i), y = l.Start(j), c = l.corridor, w = l.wall;
  const int rects[4][4] = {{x + c, y, x + c + w, y + c},
                           {x, y + c, x + c, y + c + w},
                           {x - w, y, x, y + c},
                           {x, y - w, x + c, y}};
  const bool inside[4] = {i + 1 < l.n, j + 1 < l.n, i > 0, j > 0};
  for (int d = 0; d < 4; ++d) {
    const auto& r = rects[d];
    const bool free = All(grid, r[0], r[1], r[2], r[3], OccupancyGrid::kFree);
    EXPECT_TRUE(free || All(grid, r[0], r[1], r[2], r[3], OccupancyGrid::kOccupied))
        << "wall " << d << " of (" << i << ", " << j << ") is partly open";
    EXPECT_TRUE(!free || inside[d]) << "the outer wall is open at (" << i << ", " << j << ")";
    open[d] = free;
  }
  return open;
}

int FreeComponents(const OccupancyGrid& grid) {
  std::vector<bool> seen(grid.cells.size(), false);
  int components = 0;
  for (int start = 0; start < int(grid.cells.size()); ++start) {
    if (seen[start] || grid.cells[start] != OccupancyGrid::kFree) continue;
    ++components;
    std::queue<int> queue;
    queue.push(start);
    seen[start] = true;
    while (!queue.empty()) {
      const int k = queue.front();
      queue.pop();
      const int x = k % grid.width, y = k / grid.width;
      const int next[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
      for (const auto& p : next) {
        if (!grid.Free(p[0], p[1])) continue;
        const int m = p[1] * grid.width + p[0];
        if (!seen[m]) seen[m] = true, queue.push(m);
      }
    }
  }
  return components;
}

void ExpectMazeInvariants(const OccupancyGrid& grid, const MazeArgs& a) {
  const Layout l(a);
  ASSERT_GE(l.n, 3);
  EXPECT_EQ(grid.width, l.size);
  EXPECT_EQ(grid.height, l.size);
  EXPECT_EQ(grid.resolution, a.resolution);
  EXPECT_EQ(grid.origin, Eigen::Vector2d::Zero());
  ASSERT_EQ(grid.cells.size(), std::size_t(l.size) * l.size);

  // Closed: nothing is free outside the lattice's inner area, which includes
  // the outer wall and the grid's border.
  const int lo = l.offset + l.wall, hi = l.offset + l.n * l.pitch;
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      if (x < lo || y < lo || x >= hi || y >= hi) {
        ASSERT_EQ(grid.at(x, y), OccupancyGrid::kOccupied) << x << ", " << y;
      }
    }
  }
  // No unknown cells.
  EXPECT_EQ(std::count(grid.cells.begin(), grid.cells.end(), OccupancyGrid::kUnknown), 0);

  EXPECT_EQ(FreeComponents(grid), 1);

  // Every corridor cell is free; count the kinds of places.
  int dead_ends = 0, straights = 0, quarter_turns = 0, junctions = 0, crossings = 0, openings = 0;
  for (int j = 0; j < l.n; ++j) {
    for (int i = 0; i < l.n; ++i) {
      ASSERT_TRUE(All(grid, l.Start(i), l.Start(j), l.Start(i) + l.corridor,
                      l.Start(j) + l.corridor, OccupancyGrid::kFree));
      const std::vector<bool> open = Openings(grid, l, i, j);
      const int degree = open[0] + open[1] + open[2] + open[3];
      openings += open[0] + open[1];
      if (degree == 1) ++dead_ends;
      if (degree == 2) ++((open[0] && open[2]) || (open[1] && open[3]) ? straights : quarter_turns);
      if (degree == 3) ++junctions;
      if (degree == 4) ++crossings;
    }
  }
  EXPECT_GT(dead_ends, 0);
  EXPECT_GT(quarter_turns, 0);
  EXPECT_GT(junctions, 0);
  EXPECT_GT(crossings, 0);
  // A spanning tree has n^2 - 1 openings; the loops add max(1, n^2 / 16).
  EXPECT_GE(openings, l.n * l.n - 1 + std::max(1, l.n * l.n / 16));
}

TEST(MapGenerators, MazeHasThePapersSizeAndShape) {
  const MazeArgs a;
  const Layout l(a);
  EXPECT_EQ(l.size, 540);
  EXPECT_EQ(l.n, 16);
  EXPECT_EQ(l.offset, 4);
  for (const std::uint64_t seed : {1, 2, 3, 12345}) {
    SCOPED_TRACE(seed);
    ExpectMazeInvariants(Maze(seed), a);
  }
}

TEST(MapGenerators, MazeHoldsForOtherSizes) {
  for (const MazeArgs& a : {MazeArgs{20.0, 0.05, 2.0, 0.2}, MazeArgs{10.0, 0.1, 2.5, 0.5},
                            MazeArgs{7.0, 0.25, 1.5, 0.5}, MazeArgs{100.0, 0.2, 4.0, 0.4}}) {
    SCOPED_TRACE(a.size_m);
    for (std::uint64_t seed = 0; seed < 8; ++seed) ExpectMazeInvariants(Maze(seed, a), a);
  }
}

TEST(MapGenerators, MazeIsDeterministicForASeed) {
  const OccupancyGrid a = Maze(42), b = Maze(42);
  EXPECT_TRUE(a.cells == b.cells);
  EXPECT_FALSE(a.cells == Maze(43).cells);
  EXPECT_FALSE(Maze(0).cells == Maze(1).cells);

  // The same bytes on disk.
  const TempDir dir;
  WritePgmMap(a, dir / "a.yaml");
  WritePgmMap(b, dir / "b.yaml");
  EXPECT_EQ(ReadText(dir / "a.pgm"), ReadText(dir / "b.pgm"));
}

constexpr std::uint64_t kMaze7Fingerprint = 4119970209241663783ull;

// A fingerprint of maze 7: the same on every platform and standard library
// (the generator draws no std distributions). Update it only on purpose.
TEST(MapGenerators, MazeIsStableAcrossBuilds) {
  const OccupancyGrid grid = Maze(7);
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a
  for (const std::uint8_t cell : grid.cells) hash = (hash ^ cell) * 1099511628211ull;
  RecordProperty("fingerprint", std::to_string(hash));
  EXPECT_EQ(hash, kMaze7Fingerprint);
}

TEST(MapGenerators, MazeRejectsBadArguments) {
  EXPECT_THROW(GenerateMaze(1, 54, 0), std::invalid_argument);
  EXPECT_THROW(GenerateMaze(1, 54, -0.1), std::invalid_argument);
  EXPECT_THROW(GenerateMaze(1, std::nan(""), 0.1), std::invalid_argument);
  EXPECT_THROW(GenerateMaze(1, 54, 0.1, 0), std::invalid_argument);
  EXPECT_THROW(GenerateMaze(1, 54, 0.1, 3, -1), std::invalid_argument);
  EXPECT_THROW(GenerateMaze(1, 54, 0.1, 3, INFINITY), std::invalid_argument);
  EXPECT_THROW(GenerateMaze(1, 9, 0.1, 3, 0.3), std::invalid_argument);  // 2 x 2 corridors
  EXPECT_THROW(GenerateMaze(1, 1e6, 0.1), std::invalid_argument);        // too many cells
}

void ExpectSameGrid(const OccupancyGrid& a, const OccupancyGrid& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.resolution, b.resolution);
  EXPECT_EQ(a.origin, b.origin);
  EXPECT_TRUE(a.cells == b.cells);
}

TEST(MapGenerators, WritePgmMapRoundTripsAMaze) {
  const TempDir dir;
  const OccupancyGrid maze = Maze(3);
  WritePgmMap(maze, dir / "maze.yaml");
  EXPECT_THAT(ListDir(dir.path()), ElementsAre("maze.pgm", "maze.yaml"));
  ExpectSameGrid(LoadMapServerMap(dir / "maze.yaml"), maze);

  EXPECT_EQ(ReadText(dir / "maze.yaml"),
            "image: \"maze.pgm\"\nmode: trinary\nresolution: 0.1\norigin: [0, 0, 0]\n"
            "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const std::string pgm = ReadText(dir / "maze.pgm");
  const std::string header = "P5\n540 540\n255\n";
  ASSERT_EQ(pgm.size(), header.size() + 540u * 540u);
  EXPECT_EQ(pgm.substr(0, header.size()), header);
}

TEST(MapGenerators, WritePgmMapKeepsUnknownCellsOriginAndOrientation) {
  OccupancyGrid grid(5, 3, 0.05, Eigen::Vector2d(-12.3, 4.56), OccupancyGrid::kFree);
  grid.at(0, 0) = OccupancyGrid::kOccupied;  // bottom left: the last row's first pixel
  grid.at(4, 2) = OccupancyGrid::kUnknown;   // top right: the first row's last pixel
  grid.at(2, 1) = OccupancyGrid::kUnknown;
  const TempDir dir;
  fs::create_directory(dir / "sub");
  WritePgmMap(grid, dir / "sub/odd name.yaml");
  ExpectSameGrid(LoadMapServerMap(dir / "sub/odd name.yaml"), grid);
  const std::string pgm = ReadText(dir / "sub/odd name.pgm");
  const std::string header = "P5\n5 3\n255\n";
  ASSERT_EQ(pgm.size(), header.size() + 15);
  const auto pixel = [&](int row, int column) {
    return static_cast<unsigned char>(pgm[header.size() + row * 5 + column]);
  };
  EXPECT_EQ(pixel(2, 0), 0);
  EXPECT_EQ(pixel(0, 4), 205);
  EXPECT_EQ(pixel(1, 2), 205);
  EXPECT_EQ(pixel(0, 0), 254);
}

TEST(MapGenerators, WritePgmMapFailsWithoutPartialFiles) {
  const TempDir dir;
  const OccupancyGrid grid = Maze(1, MazeArgs{10.0, 0.1, 2.5, 0.5});
  try {
    WritePgmMap(grid, dir / "missing/m.yaml");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), StartsWith("cannot write '" + (dir / "missing/m.pgm").string() + "'"));
  }
  EXPECT_TRUE(ListDir(dir.path()).empty());

  // A folder in the YAML's place: the image is written, the YAML is not, and
  // no temporary file is left.
  fs::create_directory(dir / "m.yaml");
  EXPECT_THROW(WritePgmMap(grid, dir / "m.yaml"), std::runtime_error);
  EXPECT_THAT(ListDir(dir.path()), ElementsAre("m.pgm", "m.yaml"));
  EXPECT_TRUE(ListDir(dir / "m.yaml").empty());

  OccupancyGrid broken = grid;
  broken.cells.pop_back();
  EXPECT_THROW(WritePgmMap(broken, dir / "b.yaml"), std::invalid_argument);
  broken = grid;
  broken.resolution = 0;
  EXPECT_THROW(WritePgmMap(broken, dir / "b.yaml"), std::invalid_argument);
  EXPECT_THROW(WritePgmMap(grid, dir.path() / ""), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
