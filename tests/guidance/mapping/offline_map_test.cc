// The offline map on every map (a 54 m maze, hand-built grids, the committed
// scene maps, and depot from ../shared/data): the invariants of the
// free-space cover, the route graph, route queries against a grid geodesic,
// bad queries and input, turning points and determinism. The depot checks
// are the *SharedData suites, skipped where ../shared is absent.
#include "guidance/mapping/offline_map.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <queue>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/maps/map_generators.h"
#include "engine/maps/map_server.h"
#include "guidance/mapping/ellipse_overlap.h"
#include "tests/figures.h"
#include "tests/guidance/test_maps.h"
#include "tests/shared_data.h"

namespace evacsim::guidance {
namespace {

using evacsim::testing::RecordFigure;
using test_support::Crossing;
using test_support::Fill;
using test_support::LCorridor;
using test_support::Solid;
using test_support::TJunction;

const std::filesystem::path kDepotYaml = evacsim::testing::SharedData("maps/depot.yaml");
constexpr std::uint64_t kMazeSeed = 1;

// ---------------------------------------------------------------- grids

// A 10 m room with four rooms around it behind 0.3 m walls, joined by
// doors 0.9 to 1.2 m wide (0.4 to 0.7 m once inflated).
OccupancyGrid RoomWithDoors() {
  OccupancyGrid g = Solid(30.0, 30.0);
  Fill(&g, 10.0, 10.0, 20.0, 20.0);
  Fill(&g, 2.0, 10.0, 9.7, 20.0);
  Fill(&g, 20.3, 10.0, 28.0, 20.0);
  Fill(&g, 10.0, 2.0, 20.0, 9.7);
  Fill(&g, 10.0, 20.3, 20.0, 28.0);
  Fill(&g, 9.6, 14.4, 10.1, 15.6);  // left, 1.2 m
  Fill(&g, 9.6, 11.0, 10.1, 11.9);  // left, 0.9 m
  Fill(&g, 19.9, 16.0, 20.4, 17.2);
  Fill(&g, 13.0, 9.6, 14.2, 10.1);
  Fill(&g, 17.0, 19.9, 18.0, 20.4);  // top, 1.0 m
  return g;
}

OccupancyGrid Forest() {
  OccupancyGrid g = Solid(22.0, 22.0);
  Fill(&g, 1.0, 1.0, 21.0, 21.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> c(2.0, 20.0), r(0.2, 0.7);
  for (int i = 0; i < 45; ++i) {
    const Eigen::Vector2d centre(c(rng), c(rng));
    const double radius = r(rng);
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        if ((g.CellCenter(x, y) - centre).norm() <= radius) g.at(x, y) = OccupancyGrid::kOccupied;
      }
    }
  }
  return g;
}

// Two rooms with a 1 m wall and no door between them.
OccupancyGrid TwoRooms() {
  OccupancyGrid g = Solid(20.0, 10.0);
  Fill(&g, 1.0, 1.0, 9.5, 9.0);
  Fill(&g, 10.5, 1.0, 19.0, 9.0);
  return g;
}

// An 8 x 6 m field with one pillar and no walls: the free space runs up to
// the border of the map, as it does on depot.
OccupancyGrid OpenField() {
  OccupancyGrid g(80, 60, 0.1, Eigen::Vector2d::Zero(), OccupancyGrid::kFree);
  Fill(&g, 3.0, 2.0, 3.4, 2.4, OccupancyGrid::kOccupied);
  return g;
}

// ---------------------------------------------------------------- shared maps

// 4-connected (or 8-connected) components of the unblocked cells: a label
// per cell, -1 when blocked.
std::vector<int> FreeComponents(const OfflineMap& map, int* count, bool eight = false) {
  const OccupancyGrid& g = map.grid();
  std::vector<int> label(g.cells.size(), -1);
  *count = 0;
  std::vector<int> stack;
  for (int i = 0; i < int(label.size()); ++i) {
    if (label[i] >= 0 || map.Blocked(i % g.width, i / g.width)) continue;
    label[i] = *count;
    stack = {i};
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int x = c % g.width, y = c / g.width;
      const int nx[8] = {x + 1, x - 1, x, x, x + 1, x + 1, x - 1, x - 1};
      const int ny[8] = {y, y, y + 1, y - 1, y + 1, y - 1, y + 1, y - 1};
      for (int k = 0; k < (eight ? 8 : 4); ++k) {
        if (!g.InBounds(nx[k], ny[k]) || map.Blocked(nx[k], ny[k])) continue;
        const int j = ny[k] * g.width + nx[k];
        if (label[j] < 0) label[j] = *count, stack.push_back(j);
      }
    }
    ++*count;
  }
  return label;
}

struct TestMap {
  std::string name;
  std::unique_ptr<OfflineMap> map;
  std::vector<int> free_label;
  int free_components = 0;
};

OccupancyGrid DepotGrid() {
  return engine::LoadMapServerMap(kDepotYaml);
}
OccupancyGrid Maze() {
  return engine::GenerateMaze(kMazeSeed);
}

struct MapSpec {
  const char* name;
  OccupancyGrid (*make)();
};
// The project's own maps: the maze and the small ones.
const MapSpec kMaps[] = {
    {"maze", Maze},          {"L corridor", LCorridor},          {"T junction", TJunction},
    {"crossing", Crossing},  {"room with doors", RoomWithDoors}, {"forest", Forest},
    {"two rooms", TwoRooms}, {"open field", OpenField},
};
// The real depot map, from ../shared/data: only the *SharedData tests use it.
const MapSpec kDepot = {"depot", DepotGrid};

// Each map is built once per process, when a test first needs it: depot and
// the maze take a few tenths of a second each, and ctest runs every test in
// a process of its own.
const TestMap& MapNamed(const std::string& name) {
  static std::map<std::string, std::unique_ptr<TestMap>> built;
  std::unique_ptr<TestMap>& slot = built[name];
  if (!slot) {
    const auto spec = std::find_if(std::begin(kMaps), std::end(kMaps),
                                   [&](const MapSpec& m) { return m.name == name; });
    const MapSpec* found = spec != std::end(kMaps) ? &*spec
                           : name == kDepot.name   ? &kDepot
                                                   : nullptr;
    if (found == nullptr) throw std::logic_error("no test map " + name);
    slot = std::make_unique<TestMap>();
    slot->name = name;
    slot->map = std::make_unique<OfflineMap>(found->make(), OfflineMapParams{});
    slot->free_label = FreeComponents(*slot->map, &slot->free_components);
  }
  return *slot;
}

// Every map of the project: the maze and the small ones.
std::vector<std::reference_wrapper<const TestMap>> Maps() {
  std::vector<std::reference_wrapper<const TestMap>> out;
  for (const MapSpec& m : kMaps) out.push_back(std::cref(MapNamed(m.name)));
  return out;
}

// The committed maps of the simple and maze scenes (scenes/maps/), loaded
// as map_server maps, built once per process like MapNamed's.
const TestMap& CommittedMap(const std::string& name) {
  static std::map<std::string, std::unique_ptr<TestMap>> built;
  std::unique_ptr<TestMap>& slot = built[name];
  if (!slot) {
    slot = std::make_unique<TestMap>();
    slot->name = name + " (committed)";
    slot->map = std::make_unique<OfflineMap>(
        engine::LoadMapServerMap(std::filesystem::path(EVACSIM_SOURCE_DIR) / "scenes/maps" /
                                 (name + ".yaml")),
        OfflineMapParams{});
    slot->free_label = FreeComponents(*slot->map, &slot->free_components);
  }
  return *slot;
}

// Every map of Maps() and the committed simple and maze maps.
std::vector<std::reference_wrapper<const TestMap>> MapsAndCommitted() {
  std::vector<std::reference_wrapper<const TestMap>> out = Maps();
  out.push_back(std::cref(CommittedMap("simple")));
  out.push_back(std::cref(CommittedMap("maze")));
  return out;
}

// The minor semi-axis b of an ellipse: 1 / sqrt of the largest eigenvalue of
// its shape matrix.
double MinorSemiAxis(const Ellipse& e) {
  const Eigen::Matrix2d& s = e.shape;
  const double mean = 0.5 * (s(0, 0) + s(1, 1));
  const double half = std::hypot(0.5 * (s(0, 0) - s(1, 1)), s(0, 1));
  return 1.0 / std::sqrt(mean + half);
}

// The maps are shared by all the tests of these suites (see MapNamed).
class OfflineMapInvariantsTest : public ::testing::Test {};
class OfflineMapRouteTest : public ::testing::Test {};
class OfflineMapTurnsTest : public ::testing::Test {};

// The same checks on depot: they skip, naming the file, without ../shared.
class DepotMapTest : public ::testing::Test {
 protected:
  void SetUp() override { EVACSIM_REQUIRE_SHARED_DATA(kDepotYaml); }
  static const TestMap& Depot() { return MapNamed(kDepot.name); }
};
class OfflineMapInvariantsSharedData : public DepotMapTest {};
class OfflineMapRouteSharedData : public DepotMapTest {};
class OfflineMapTurnsSharedData : public DepotMapTest {};

// A figure of map t for RecordProperty: "<map>.<what>", the map's name with
// '_' for what is not a letter or a digit ("L_corridor.coverage").
std::string Figure(const TestMap& t, const std::string& what) {
  std::string key;
  for (char c : t.name) {
    const bool word = std::isalnum(static_cast<unsigned char>(c));
    if (word || (!key.empty() && key.back() != '_')) key += word ? c : '_';
  }
  while (!key.empty() && key.back() == '_') key.pop_back();
  return key + "." + what;
}

// Calls visit(x, y) for the cells of e's bounding box that are in the grid.
template <typename Visit>
void ForEachCellInBox(const OccupancyGrid& g, const Ellipse& e, Visit visit) {
  const Eigen::Matrix2d inv = e.shape.inverse();
  const Eigen::Vector2d ext(std::sqrt(inv(0, 0)), std::sqrt(inv(1, 1)));
  const Eigen::Vector2d lo = (e.center - ext - g.origin) / g.resolution;
  const Eigen::Vector2d hi = (e.center + ext - g.origin) / g.resolution;
  const int x0 = std::max(0, int(std::floor(lo.x())) - 1);
  const int y0 = std::max(0, int(std::floor(lo.y())) - 1);
  const int x1 = std::min(g.width - 1, int(std::ceil(hi.x())) + 1);
  const int y1 = std::min(g.height - 1, int(std::ceil(hi.y())) + 1);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) visit(x, y);
  }
}

// Per cell, the first ellipse holding its centre, or -1.
std::vector<int> FirstHolder(const OfflineMap& map) {
  const OccupancyGrid& g = map.grid();
  std::vector<int> first(g.cells.size(), -1);
  for (int e = 0; e < int(map.ellipses().size()); ++e) {
    const Ellipse& el = map.ellipses()[e];
    ForEachCellInBox(g, el, [&](int x, int y) {
      int& f = first[size_t(y) * g.width + x];
      if (f < 0 && el.Level(g.CellCenter(x, y)) <= 1.0) f = e;
    });
  }
  return first;
}

std::string Cell(int x, int y) {
  return "(" + std::to_string(x) + ", " + std::to_string(y) + ")";
}

// ---------------------------------------------------------------- invariants

void ExpectNoEllipseHoldsTheCentreOfABlockedCell(const TestMap& t) {
  SCOPED_TRACE(t.name);
  const OfflineMap& map = *t.map;
  const OccupancyGrid& g = map.grid();
  ASSERT_FALSE(map.ellipses().empty());
  long bad = 0;
  std::string first;
  for (int e = 0; e < int(map.ellipses().size()); ++e) {
    const Ellipse& el = map.ellipses()[e];
    EXPECT_TRUE(IsWellFormed(el)) << "ellipse " << e;
    ForEachCellInBox(g, el, [&](int x, int y) {
      if (map.Blocked(x, y) && el.Level(g.CellCenter(x, y)) <= 1.0) {
        if (bad++ == 0) first = "ellipse " + std::to_string(e) + " holds cell " + Cell(x, y);
      }
    });
  }
  EXPECT_EQ(bad, 0) << first;
}

TEST_F(OfflineMapInvariantsTest, NoEllipseHoldsTheCentreOfABlockedCell) {
  for (const TestMap& t : Maps()) ExpectNoEllipseHoldsTheCentreOfABlockedCell(t);
}

TEST_F(OfflineMapInvariantsSharedData, NoEllipseHoldsTheCentreOfABlockedCell) {
  ExpectNoEllipseHoldsTheCentreOfABlockedCell(Depot());
}

// Outside the map is blocked too (BlockedAt, and the clearance is capped by
// the border), so no ellipse reaches beyond it by more than a cell.
void ExpectEllipsesStayInsideTheMap(const TestMap& t) {
  SCOPED_TRACE(t.name);
  const OccupancyGrid& g = t.map->grid();
  const Eigen::Vector2d lo = g.origin.array() - g.resolution;
  const Eigen::Vector2d hi =
      g.origin + Eigen::Vector2d(g.width + 1.0, g.height + 1.0) * g.resolution;
  int outside = 0;
  double worst = 0.0;
  for (const Ellipse& e : t.map->ellipses()) {
    const Eigen::Matrix2d inv = e.shape.inverse();
    const Eigen::Vector2d ext(std::sqrt(inv(0, 0)), std::sqrt(inv(1, 1)));
    const double beyond = std::max(((e.center - ext) - lo).cwiseMin(0.0).cwiseAbs().maxCoeff(),
                                   ((e.center + ext) - hi).cwiseMax(0.0).maxCoeff());
    outside += beyond > 0.0;
    worst = std::max(worst, beyond);
  }
  EXPECT_EQ(outside, 0) << outside << " of " << t.map->ellipses().size()
                        << " ellipses reach beyond the map, the worst by " << worst << " m";
}

TEST_F(OfflineMapInvariantsTest, EllipsesStayInsideTheMap) {
  for (const TestMap& t : Maps()) ExpectEllipsesStayInsideTheMap(t);
}

TEST_F(OfflineMapInvariantsSharedData, EllipsesStayInsideTheMap) {
  ExpectEllipsesStayInsideTheMap(Depot());
}

void ExpectCoversNinetyPercentOfTheFreeCellsAndOwnersAreFirstHolders(const TestMap& t) {
  SCOPED_TRACE(t.name);
  const OfflineMap& map = *t.map;
  const OccupancyGrid& g = map.grid();
  const std::vector<int> first = FirstHolder(map);
  long free_cells = 0, covered = 0, mismatched = 0;
  std::string first_mismatch;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const int f = first[size_t(y) * g.width + x];
      if (f != map.OwnerOf(x, y) && mismatched++ == 0) {
        first_mismatch = "cell " + Cell(x, y) + ": OwnerOf " + std::to_string(map.OwnerOf(x, y)) +
                         ", first holder " + std::to_string(f);
      }
      if (map.Blocked(x, y)) continue;
      ++free_cells;
      covered += f >= 0;
    }
  }
  EXPECT_EQ(mismatched, 0) << first_mismatch;
  ASSERT_GT(free_cells, 0);
  const double coverage = double(covered) / free_cells;
  EXPECT_GE(coverage, 0.9);
  EXPECT_EQ(std::lround(map.coverage() * free_cells), covered);
  EXPECT_NEAR(map.coverage(), coverage, 1e-12);
  RecordFigure(Figure(t, "width"), g.width);
  RecordFigure(Figure(t, "height"), g.height);
  RecordFigure(Figure(t, "free_cells"), free_cells);
  RecordFigure(Figure(t, "coverage"), coverage);
  RecordFigure(Figure(t, "ellipses"), map.ellipses().size());
  RecordFigure(Figure(t, "nodes"), map.nodes().size());
  RecordFigure(Figure(t, "edges"), map.edges().size());
  RecordFigure(Figure(t, "components"), map.components());
  RecordFigure(Figure(t, "free_4_components"), t.free_components);
}

TEST_F(OfflineMapInvariantsTest, CoversNinetyPercentOfTheFreeCellsAndOwnersAreFirstHolders) {
  for (const TestMap& t : Maps())
    ExpectCoversNinetyPercentOfTheFreeCellsAndOwnersAreFirstHolders(t);
}

TEST_F(OfflineMapInvariantsSharedData, CoversNinetyPercentOfTheFreeCellsAndOwnersAreFirstHolders) {
  ExpectCoversNinetyPercentOfTheFreeCellsAndOwnersAreFirstHolders(Depot());
}

// Cells connected through the free space are connected in the overlap graph,
// and the other way round: the free components that hold a covered cell and
// the graph's components correspond one to one.
void ExpectFreeSpaceConnectivityIsTheOverlapGraphs(const TestMap& t) {
  SCOPED_TRACE(t.name);
  const OfflineMap& map = *t.map;
  const OccupancyGrid& g = map.grid();
  long adjacent_split = 0;
  std::string first_split;
  std::map<int, std::set<int>> graph_of_free, free_of_graph;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (map.Blocked(x, y) || map.OwnerOf(x, y) < 0) continue;
      const int c = map.ComponentOf(map.OwnerOf(x, y));
      graph_of_free[t.free_label[size_t(y) * g.width + x]].insert(c);
      free_of_graph[c].insert(t.free_label[size_t(y) * g.width + x]);
      const int nx[2] = {x + 1, x}, ny[2] = {y, y + 1};
      for (int k = 0; k < 2; ++k) {
        if (!g.InBounds(nx[k], ny[k]) || map.Blocked(nx[k], ny[k])) continue;
        const int o = map.OwnerOf(nx[k], ny[k]);
        if (o >= 0 && map.ComponentOf(o) != c && adjacent_split++ == 0) {
          first_split = "cells " + Cell(x, y) + " and " + Cell(nx[k], ny[k]);
        }
      }
    }
  }
  EXPECT_EQ(adjacent_split, 0) << "4-adjacent covered cells in different graph components, "
                               << "first " << first_split;
  for (const auto& [free, graphs] : graph_of_free) {
    EXPECT_EQ(graphs.size(), 1u) << "free component " << free << " spans " << graphs.size()
                                 << " graph components";
  }
  for (const auto& [graph, frees] : free_of_graph) {
    EXPECT_EQ(frees.size(), 1u) << "graph component " << graph << " spans " << frees.size()
                                << " free components";
  }
  EXPECT_EQ(map.components(), int(graph_of_free.size()));
  for (int e = 0; e < int(map.ellipses().size()); ++e) {
    ASSERT_GE(map.ComponentOf(e), 0);
    ASSERT_LT(map.ComponentOf(e), map.components());
  }
}

TEST_F(OfflineMapInvariantsTest, FreeSpaceConnectivityIsTheOverlapGraphs) {
  for (const TestMap& t : Maps()) ExpectFreeSpaceConnectivityIsTheOverlapGraphs(t);
}

TEST_F(OfflineMapInvariantsSharedData, FreeSpaceConnectivityIsTheOverlapGraphs) {
  ExpectFreeSpaceConnectivityIsTheOverlapGraphs(Depot());
}

void ExpectNodesBelongToOverlappingPairs(const TestMap& t) {
  SCOPED_TRACE(t.name);
  const OfflineMap& map = *t.map;
  const int m = int(map.ellipses().size());
  for (size_t k = 0; k < map.nodes().size(); ++k) {
    const RouteNode& n = map.nodes()[k];
    ASSERT_TRUE(n.ellipse_a >= 0 && n.ellipse_a < m && n.ellipse_b >= 0 && n.ellipse_b < m)
        << "node " << k;
    EXPECT_NE(n.ellipse_a, n.ellipse_b) << "node " << k;
    EXPECT_GE(n.depth, 0.0) << "node " << k;
    EXPECT_LE(n.depth, 1.0) << "node " << k;
    const double la = map.ellipses()[n.ellipse_a].Level(n.position);
    const double lb = map.ellipses()[n.ellipse_b].Level(n.position);
    EXPECT_LE(std::max(la, lb), 1.0) << "node " << k << " is not inside both ellipses";
    EXPECT_LE(std::max(la, lb), 1.0 - n.depth + 1e-6) << "node " << k;
    EXPECT_EQ(map.ComponentOf(n.ellipse_a), map.ComponentOf(n.ellipse_b)) << "node " << k;
    // The depth is the Gilitschenski-Hanebeck K of the pair.
    const Overlap o = TestOverlap(map.ellipses()[n.ellipse_a], map.ellipses()[n.ellipse_b]);
    EXPECT_NEAR(o.depth, n.depth, 1e-9) << "node " << k;
    EXPECT_FALSE(map.BlockedAt(n.position)) << "node " << k;
  }
}

TEST_F(OfflineMapInvariantsTest, NodesBelongToOverlappingPairs) {
  for (const TestMap& t : Maps()) ExpectNodesBelongToOverlappingPairs(t);
}

TEST_F(OfflineMapInvariantsSharedData, NodesBelongToOverlappingPairs) {
  ExpectNodesBelongToOverlappingPairs(Depot());
}

// Each node is inside both ellipses of its pair with its depth as the
// margin: level <= 1 - depth + 1e-9 in both.
void ExpectNodesLieInsideBothEllipsesWithTheirDepthAsMargin(const TestMap& t) {
  SCOPED_TRACE(t.name);
  const OfflineMap& map = *t.map;
  double worst = -1.0;
  int over = 0, worst_node = -1;
  for (size_t k = 0; k < map.nodes().size(); ++k) {
    const RouteNode& n = map.nodes()[k];
    const double level = std::max(map.ellipses()[n.ellipse_a].Level(n.position),
                                  map.ellipses()[n.ellipse_b].Level(n.position));
    const double excess = level - (1.0 - n.depth);
    over += excess > 1e-9;
    if (excess > worst) worst = excess, worst_node = int(k);
  }
  EXPECT_LE(worst, 1e-9) << over << " of " << map.nodes().size()
                         << " nodes have a level above 1 - depth + 1e-9; worst excess " << worst
                         << " at node " << worst_node;
}

TEST_F(OfflineMapInvariantsTest, NodesLieInsideBothEllipsesWithTheirDepthAsMargin) {
  for (const TestMap& t : Maps()) ExpectNodesLieInsideBothEllipsesWithTheirDepthAsMargin(t);
}

TEST_F(OfflineMapInvariantsSharedData, NodesLieInsideBothEllipsesWithTheirDepthAsMargin) {
  ExpectNodesLieInsideBothEllipsesWithTheirDepthAsMargin(Depot());
}

void ExpectEdgesJoinNodesInsideTheirEllipse(const TestMap& t) {
  SCOPED_TRACE(t.name);
  const OfflineMap& map = *t.map;
  const int v = int(map.nodes().size()), m = int(map.ellipses().size());
  std::set<std::pair<int, int>> pairs;
  for (size_t i = 0; i < map.edges().size(); ++i) {
    const RouteEdge& e = map.edges()[i];
    ASSERT_TRUE(e.from >= 0 && e.from < v && e.to >= 0 && e.to < v) << "edge " << i;
    ASSERT_TRUE(e.ellipse >= 0 && e.ellipse < m) << "edge " << i;
    EXPECT_NE(e.from, e.to) << "edge " << i;
    EXPECT_TRUE(pairs.insert({std::min(e.from, e.to), std::max(e.from, e.to)}).second)
        << "edge " << i << " repeats a pair";
    const Ellipse& el = map.ellipses()[e.ellipse];
    const Eigen::Vector2d a = map.nodes()[e.from].position, b = map.nodes()[e.to].position;
    EXPECT_LE(el.Level(a), 1.0 + 1e-12) << "edge " << i;
    EXPECT_LE(el.Level(b), 1.0 + 1e-12) << "edge " << i;
    // Lengths are kept in single precision for Floyd-Warshall.
    EXPECT_NEAR(e.length, (a - b).norm(), 1e-6 * std::max(1.0, (a - b).norm())) << "edge " << i;
  }
}

TEST_F(OfflineMapInvariantsTest, EdgesJoinNodesInsideTheirEllipse) {
  for (const TestMap& t : Maps()) ExpectEdgesJoinNodesInsideTheirEllipse(t);
}

TEST_F(OfflineMapInvariantsSharedData, EdgesJoinNodesInsideTheirEllipse) {
  ExpectEdgesJoinNodesInsideTheirEllipse(Depot());
}

// Each edge goes through the widest ellipse (largest minor semi-axis) that
// holds both of its nodes, and costs its length times the narrowness
// penalty of that ellipse; no ellipse holding both nodes costs less.
void ExpectEdgesTakeTheWidestEllipseHoldingBothNodes(const TestMap& t) {
  const OfflineMapParams params;
  const auto cost_in = [&](double length, double b) {
    return length *
           (1.0 + params.narrow_penalty * (1.0 - std::min(b, params.wide_m) / params.wide_m));
  };
  SCOPED_TRACE(t.name);
  const OfflineMap& map = *t.map;
  const std::vector<Ellipse>& el = map.ellipses();
  std::vector<double> b(el.size());
  for (size_t i = 0; i < el.size(); ++i) b[i] = MinorSemiAxis(el[i]);
  long narrower = 0, below_wide = 0, dearer = 0, bad_cost = 0, outside = 0;
  double worst_gap = 0.0;
  std::string first_narrower, first_dearer;
  for (size_t i = 0; i < map.edges().size(); ++i) {
    const RouteEdge& e = map.edges()[i];
    const Eigen::Vector2d p = map.nodes()[e.from].position, q = map.nodes()[e.to].position;
    outside += !(el[e.ellipse].Contains(p) && el[e.ellipse].Contains(q));
    if (std::abs(e.cost - cost_in(e.length, b[e.ellipse])) > 1e-9 * std::max(1.0, e.cost)) {
      ++bad_cost;
    }
    int widest = e.ellipse;
    double cheapest = e.cost;
    for (int k = 0; k < int(el.size()); ++k) {
      if (!el[k].Contains(p) || !el[k].Contains(q)) continue;
      if (b[k] > b[widest]) widest = k;
      cheapest = std::min(cheapest, cost_in(e.length, b[k]));
    }
    if (widest != e.ellipse) {
      worst_gap = std::max(worst_gap, b[widest] - b[e.ellipse]);
      below_wide += b[e.ellipse] < params.wide_m;
      if (narrower++ == 0) {
        std::ostringstream msg;
        msg << "edge " << i << " (nodes " << e.from << ", " << e.to << ") takes ellipse "
            << e.ellipse << " with b = " << b[e.ellipse] << " m; ellipse " << widest
            << " holds both nodes with b = " << b[widest] << " m";
        first_narrower = msg.str();
      }
    }
    if (cheapest < e.cost - 1e-9 * std::max(1.0, e.cost) && dearer++ == 0) {
      std::ostringstream msg;
      msg << "edge " << i << " costs " << e.cost << ", another holder " << cheapest;
      first_dearer = msg.str();
    }
  }
  RecordFigure(Figure(t, "edges"), map.edges().size());
  RecordFigure(Figure(t, "edges_not_in_the_widest_holder"), narrower);
  RecordFigure(Figure(t, "widest_holder_worst_gap_m"), worst_gap);
  RecordFigure(Figure(t, "edges_not_in_the_widest_holder_below_wide_m"), below_wide);
  RecordFigure(Figure(t, "edges_not_the_cheapest"), dearer);
  EXPECT_EQ(outside, 0) << "edges whose ellipse does not hold both nodes";
  EXPECT_EQ(bad_cost, 0) << "edges whose cost is not length x the narrowness penalty";
  EXPECT_EQ(dearer, 0) << dearer << " edges are dearer than through another holder; first "
                       << first_dearer;
  EXPECT_EQ(narrower, 0) << narrower << " of " << map.edges().size()
                         << " edges are not in the widest ellipse holding both nodes ("
                         << below_wide << " of them in one narrower than wide_m); first "
                         << first_narrower;
}

TEST_F(OfflineMapInvariantsTest, EdgesTakeTheWidestEllipseHoldingBothNodes) {
  for (const TestMap& t : MapsAndCommitted()) ExpectEdgesTakeTheWidestEllipseHoldingBothNodes(t);
}

TEST_F(OfflineMapInvariantsSharedData, EdgesTakeTheWidestEllipseHoldingBothNodes) {
  ExpectEdgesTakeTheWidestEllipseHoldingBothNodes(Depot());
}

int FindRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// What routing needs of the graph: every ellipse that overlaps another holds
// a node, and the nodes of one overlap component are connected by edges.
void ExpectRouteGraphIsAsConnectedAsTheOverlaps(const TestMap& t) {
  SCOPED_TRACE(t.name);
  const OfflineMap& map = *t.map;
  const int m = int(map.ellipses().size()), v = int(map.nodes().size());
  std::vector<int> size(map.components(), 0);
  for (int e = 0; e < m; ++e) ++size[map.ComponentOf(e)];
  long bare = 0;
  for (int e = 0; e < m; ++e) {
    if (size[map.ComponentOf(e)] < 2) continue;
    const bool holds = std::any_of(map.nodes().begin(), map.nodes().end(), [&](const auto& n) {
      return map.ellipses()[e].Level(n.position) <= 1.0;
    });
    bare += !holds;
  }
  EXPECT_EQ(bare, 0) << "ellipses in a shared component hold no node";
  std::vector<int> parent(v);
  for (int k = 0; k < v; ++k) parent[k] = k;
  for (const RouteEdge& e : map.edges()) parent[FindRoot(parent, e.from)] = FindRoot(parent, e.to);
  std::map<int, std::set<int>> roots;
  for (int k = 0; k < v; ++k) {
    roots[map.ComponentOf(map.nodes()[k].ellipse_a)].insert(FindRoot(parent, k));
  }
  for (const auto& [c, r] : roots) {
    EXPECT_EQ(r.size(), 1u) << "the nodes of component " << c << " fall apart in " << r.size();
  }
}

TEST_F(OfflineMapInvariantsTest, RouteGraphIsAsConnectedAsTheOverlaps) {
  for (const TestMap& t : Maps()) ExpectRouteGraphIsAsConnectedAsTheOverlaps(t);
}

TEST_F(OfflineMapInvariantsSharedData, RouteGraphIsAsConnectedAsTheOverlaps) {
  ExpectRouteGraphIsAsConnectedAsTheOverlaps(Depot());
}

// ---------------------------------------------------------------- routes

// Grid geodesic distances (m) from one cell over unblocked cells,
// 8-connected.
std::vector<double> Geodesic(const OfflineMap& map, int sx, int sy) {
  const OccupancyGrid& g = map.grid();
  std::vector<double> d(g.cells.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  d[size_t(sy) * g.width + sx] = 0.0;
  open.push({0.0, sy * g.width + sx});
  while (!open.empty()) {
    const auto [dc, c] = open.top();
    open.pop();
    if (dc > d[c]) continue;
    const int x = c % g.width, y = c / g.width;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if ((!dx && !dy) || !g.InBounds(nx, ny) || map.Blocked(nx, ny)) continue;
        const double nd = dc + g.resolution * ((dx && dy) ? M_SQRT2 : 1.0);
        const int j = ny * g.width + nx;
        if (nd < d[j]) d[j] = nd, open.push({nd, j});
      }
    }
  }
  return d;
}

// A query between the centres of two random free cells of one 4-connected
// free component, with the grid geodesic between them.
struct RouteSample {
  Eigen::Vector2d start, goal;
  RouteQuery query;
  double geodesic = 0.0;
};

std::string Describe(const RouteSample& r) {
  std::ostringstream out;
  out << "start (" << r.start.x() << ", " << r.start.y() << ") goal (" << r.goal.x() << ", "
      << r.goal.y() << ")";
  return out.str();
}

std::vector<RouteSample> RandomQueries(const TestMap& t, int starts, int goals_per_start,
                                       std::uint64_t seed) {
  const OfflineMap& map = *t.map;
  const OccupancyGrid& g = map.grid();
  std::vector<int> free_cells;
  for (int i = 0; i < int(g.cells.size()); ++i) {
    if (t.free_label[i] >= 0) free_cells.push_back(i);
  }
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, free_cells.size() - 1);
  std::vector<RouteSample> out;
  for (int s = 0; s < starts; ++s) {
    const int sc = free_cells[pick(rng)];
    const std::vector<double> geo = Geodesic(map, sc % g.width, sc / g.width);
    for (int k = 0; k < goals_per_start; ++k) {
      int gc = -1;
      for (int tries = 0; tries < 10000 && gc < 0; ++tries) {
        const int c = free_cells[pick(rng)];
        if (t.free_label[c] == t.free_label[sc] && c != sc) gc = c;
      }
      if (gc < 0) continue;
      RouteSample r;
      r.start = g.CellCenter(sc % g.width, sc / g.width);
      r.goal = g.CellCenter(gc % g.width, gc / g.width);
      r.query = map.Query(r.start, r.goal);
      r.geodesic = geo[gc];
      out.push_back(std::move(r));
    }
  }
  return out;
}

// 100 queries on depot and the maze, 24 on each small map; computed once.
const std::vector<RouteSample>& Samples(const TestMap& t) {
  static std::map<std::string, std::vector<RouteSample>> cache;
  auto it = cache.find(t.name);
  if (it == cache.end()) {
    const bool big = t.name == "depot" || t.name == "maze";
    it = cache.emplace(t.name, RandomQueries(t, big ? 10 : 4, big ? 10 : 6, big ? 42 : 9)).first;
  }
  return it->second;
}

bool Covered(const OfflineMap& map, const Eigen::Vector2d& p) {
  return std::any_of(map.ellipses().begin(), map.ellipses().end(),
                     [&](const Ellipse& e) { return e.Level(p) <= 1.0; });
}

double LowestLevel(const OfflineMap& map, const Eigen::Vector2d& p) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const Ellipse& e : map.ellipses()) lowest = std::min(lowest, e.Level(p));
  return lowest;
}

// The legs of one successful query: each waypoint ends its leg in the leg's
// ellipse and starts the next leg in the next one; the start is in the
// first ellipse and the goal, the last waypoint, in the last. An end in no
// ellipse (a sliver along a wall) is joined through the ellipse it is least
// outside of (OfflineMap::Query).
void ExpectSoundLegs(const OfflineMap& map, const RouteSample& s) {
  SCOPED_TRACE(Describe(s));
  const RouteQuery& q = s.query;
  ASSERT_EQ(q.status, RouteStatus::kOk) << q.message;
  EXPECT_TRUE(q.message.empty()) << q.message;
  const Route& r = q.route;
  ASSERT_FALSE(r.waypoints.empty());
  ASSERT_EQ(r.ellipses.size(), r.waypoints.size());
  EXPECT_EQ(r.waypoints.back(), s.goal);
  const bool goal_covered = Covered(map, s.goal);
  const size_t n = r.waypoints.size();
  for (size_t i = 0; i < n; ++i) {
    if (i + 1 < n || goal_covered) {
      EXPECT_LE(r.ellipses[i].Level(r.waypoints[i]), 1.0 + 1e-9) << "waypoint " << i;
    } else {
      EXPECT_EQ(r.ellipses[i].Level(s.goal), LowestLevel(map, s.goal)) << "uncovered goal";
    }
    if (i + 1 < n) {
      EXPECT_LE(r.ellipses[i + 1].Level(r.waypoints[i]), 1.0 + 1e-9) << "waypoint " << i;
    }
  }
  if (Covered(map, s.start)) {
    EXPECT_LE(r.ellipses.front().Level(s.start), 1.0 + 1e-9);
  } else {
    EXPECT_EQ(r.ellipses.front().Level(s.start), LowestLevel(map, s.start)) << "uncovered start";
  }
  double polyline = (r.waypoints.front() - s.start).norm();
  for (size_t i = 0; i + 1 < n; ++i) polyline += (r.waypoints[i + 1] - r.waypoints[i]).norm();
  const double straight = (s.goal - s.start).norm();
  EXPECT_GE(q.length_m, straight - 1e-9);
  EXPECT_GE(polyline, straight - 1e-9);
  // Merged legs skip nodes, so the polyline is at most the graph length.
  EXPECT_LE(polyline, q.length_m + 1e-4);
}

void ExpectRandomQueriesGiveSoundLegs(const TestMap& t) {
  SCOPED_TRACE(t.name);
  const std::vector<RouteSample>& samples = Samples(t);
  EXPECT_GE(samples.size(), t.name == "depot" || t.name == "maze" ? 90u : 20u);
  int uncovered = 0;
  for (const RouteSample& s : samples) {
    ExpectSoundLegs(*t.map, s);
    uncovered += !Covered(*t.map, s.start) + !Covered(*t.map, s.goal);
  }
  RecordFigure(Figure(t, "queries"), samples.size());
  RecordFigure(Figure(t, "ends_in_no_ellipse"), uncovered);
}

TEST_F(OfflineMapRouteTest, RandomQueriesGiveSoundLegs) {
  for (const TestMap& t : Maps()) ExpectRandomQueriesGiveSoundLegs(t);
}

TEST_F(OfflineMapRouteSharedData, RandomQueriesGiveSoundLegs) {
  ExpectRandomQueriesGiveSoundLegs(Depot());
}

// The polyline start -> waypoints, sampled every 5 cm, stays in unblocked
// cells (and in the map).
void ExpectRandomQueriesStayInFreeCells(const TestMap& t) {
  SCOPED_TRACE(t.name);
  const OfflineMap& map = *t.map;
  int bad_routes = 0;
  std::string first;
  for (const RouteSample& s : Samples(t)) {
    if (s.query.status != RouteStatus::kOk) continue;
    const Route& r = s.query.route;
    std::vector<Eigen::Vector2d> line = {s.start};
    line.insert(line.end(), r.waypoints.begin(), r.waypoints.end());
    bool bad = false;
    for (size_t i = 0; i + 1 < line.size() && !bad; ++i) {
      const int steps = std::max(1, int(std::ceil((line[i + 1] - line[i]).norm() / 0.05)));
      for (int k = 0; k <= steps && !bad; ++k) {
        const Eigen::Vector2d p = line[i] + (line[i + 1] - line[i]) * (double(k) / steps);
        if (!map.BlockedAt(p)) continue;
        bad = true;
        if (!bad_routes) {
          const Eigen::Vector2i c = map.grid().CellOf(p);
          std::ostringstream msg;
          msg << Describe(s) << ", leg " << i << " at (" << p.x() << ", " << p.y() << "), level "
              << r.ellipses[i].Level(p) << " in the leg's ellipse";
          if (map.grid().InBounds(c.x(), c.y())) {
            const Eigen::Vector2d centre = map.grid().CellCenter(c.x(), c.y());
            msg << ", in blocked cell (" << c.x() << ", " << c.y() << ") whose centre is "
                << (centre - p).norm() << " m away, at level " << r.ellipses[i].Level(centre);
          } else {
            msg << ", outside the map";
          }
          first = msg.str();
        }
      }
    }
    bad_routes += bad;
  }
  EXPECT_EQ(bad_routes, 0) << bad_routes << " of " << Samples(t).size()
                           << " routes enter blocked cells; first: " << first;
}

TEST_F(OfflineMapRouteTest, RandomQueriesStayInFreeCells) {
  for (const TestMap& t : Maps()) ExpectRandomQueriesStayInFreeCells(t);
}

TEST_F(OfflineMapRouteSharedData, RandomQueriesStayInFreeCells) {
  ExpectRandomQueriesStayInFreeCells(Depot());
}

void ExpectNearGeodesic(const TestMap& t) {
  SCOPED_TRACE(t.name);
  double worst = 0.0, sum = 0.0;
  int over = 0, n = 0;
  std::string worst_query;
  for (const RouteSample& s : Samples(t)) {
    if (s.query.status != RouteStatus::kOk) continue;
    ASSERT_TRUE(std::isfinite(s.geodesic)) << Describe(s);
    const double ratio = s.query.length_m / s.geodesic;
    ++n;
    sum += ratio;
    over += ratio > 1.6;
    if (ratio > worst) {
      std::ostringstream msg;
      msg << Describe(s) << ": route " << s.query.length_m << " m, grid geodesic " << s.geodesic
          << " m";
      worst = ratio;
      worst_query = msg.str();
    }
  }
  ASSERT_GT(n, 0);
  RecordFigure(Figure(t, "routes"), n);
  RecordFigure(Figure(t, "route_over_geodesic_worst"), worst);
  RecordFigure(Figure(t, "route_over_geodesic_mean"), sum / n);
  RecordFigure(Figure(t, "routes_over_1.6_geodesics"), over);
  EXPECT_LE(worst, 1.6) << over << " of " << n
                        << " routes are longer than 1.6 x the 8-connected grid geodesic; worst "
                        << worst_query;
}

TEST_F(OfflineMapRouteTest, RoutesOnTheMazeAreAtMost1p6TimesTheGridGeodesic) {
  ExpectNearGeodesic(MapNamed("maze"));
}

TEST_F(OfflineMapRouteSharedData, RoutesOnDepotAreAtMost1p6TimesTheGridGeodesic) {
  ExpectNearGeodesic(Depot());
}

TEST_F(OfflineMapRouteTest, RoutesOnSmallMapsAreAtMost1p6TimesTheGridGeodesic) {
  for (const TestMap& t : Maps()) {
    if (t.name != "maze") ExpectNearGeodesic(t);
  }
}

TEST_F(OfflineMapRouteTest, StartAndGoalInOneEllipseIsOneLeg) {
  const OfflineMap& map = *MapNamed("L corridor").map;
  RouteSample s;
  s.start = {5.0, 3.5};
  s.goal = {8.0, 3.6};
  s.query = map.Query(s.start, s.goal);
  ExpectSoundLegs(map, s);
  ASSERT_EQ(s.query.route.waypoints.size(), 1u);
  EXPECT_NEAR(s.query.length_m, (s.goal - s.start).norm(), 1e-12);
  // Around the corner takes more than one leg.
  s.goal = {18.5, 18.0};
  s.query = map.Query(s.start, s.goal);
  ExpectSoundLegs(map, s);
  EXPECT_GE(s.query.route.waypoints.size(), 2u);
}

// Samples(t) for the maps of Maps(), and 60 queries on each committed map
// (CommittedMap); computed once.
const std::vector<RouteSample>& SamplesOf(const TestMap& t) {
  if (t.name.find("(committed)") == std::string::npos) return Samples(t);
  static std::map<std::string, std::vector<RouteSample>> cache;
  auto it = cache.find(t.name);
  if (it == cache.end()) it = cache.emplace(t.name, RandomQueries(t, 6, 10, 7)).first;
  return it->second;
}

// The legs of one successful query, as the follower flies them: leg i runs
// from the start (i = 0) or waypoint i - 1 to waypoint i inside ellipse i,
// which holds both of its ends (those in some ellipse: an uncovered start or
// goal is joined through its nearest ellipse, see ExpectSoundLegs), and
// length_m is the length of that polyline.
void ExpectLegsHoldTheirEnds(const OfflineMap& map, const RouteSample& s, double* min_b) {
  SCOPED_TRACE(Describe(s));
  const RouteQuery& q = s.query;
  ASSERT_EQ(q.status, RouteStatus::kOk) << q.message;
  const Route& r = q.route;
  ASSERT_EQ(r.ellipses.size(), r.waypoints.size());
  ASSERT_FALSE(r.waypoints.empty());
  double polyline = 0.0;
  Eigen::Vector2d from = s.start;
  for (size_t i = 0; i < r.waypoints.size(); ++i) {
    const Eigen::Vector2d& to = r.waypoints[i];
    if (i > 0 || Covered(map, s.start)) {
      EXPECT_LE(r.ellipses[i].Level(from), 1.0 + 1e-9) << "leg " << i << " start";
    }
    if (i + 1 < r.waypoints.size() || Covered(map, s.goal)) {
      EXPECT_LE(r.ellipses[i].Level(to), 1.0 + 1e-9) << "leg " << i << " end";
    }
    *min_b = std::min(*min_b, MinorSemiAxis(r.ellipses[i]));
    polyline += (to - from).norm();
    from = to;
  }
  EXPECT_NEAR(q.length_m, polyline, 1e-9 * std::max(1.0, polyline));
}

void ExpectRandomQueriesHaveLegsHoldingBothEndsAndThePolylineLength(const TestMap& t) {
  SCOPED_TRACE(t.name);
  const std::vector<RouteSample>& samples = SamplesOf(t);
  EXPECT_GE(samples.size(), 20u);
  double min_b = std::numeric_limits<double>::infinity();
  for (const RouteSample& s : samples) ExpectLegsHoldTheirEnds(*t.map, s, &min_b);
  RecordFigure(Figure(t, "queries"), samples.size());
  RecordFigure(Figure(t, "narrowest_leg_b_m"), min_b);
}

TEST_F(OfflineMapRouteTest, RandomQueriesHaveLegsHoldingBothEndsAndThePolylineLength) {
  for (const TestMap& t : MapsAndCommitted())
    ExpectRandomQueriesHaveLegsHoldingBothEndsAndThePolylineLength(t);
}

TEST_F(OfflineMapRouteSharedData, RandomQueriesHaveLegsHoldingBothEndsAndThePolylineLength) {
  ExpectRandomQueriesHaveLegsHoldingBothEndsAndThePolylineLength(Depot());
}

// Query re-assigns each leg to the widest ellipse (largest minor semi-axis)
// holding both of its ends: no other ellipse holds both and is wider.
// Counts the legs that a wider ellipse holds (none holds an end in no
// ellipse, so such legs count as widest).
int LegsWithAWiderHolder(const OfflineMap& map, const RouteSample& s, std::string* first) {
  const Route& r = s.query.route;
  if (s.query.status != RouteStatus::kOk) return 0;
  int wider = 0;
  Eigen::Vector2d from = s.start;
  for (size_t i = 0; i < r.waypoints.size(); ++i) {
    const Eigen::Vector2d& to = r.waypoints[i];
    const double b = MinorSemiAxis(r.ellipses[i]);
    double widest = b;
    for (const Ellipse& e : map.ellipses()) {
      if (e.Contains(from) && e.Contains(to)) widest = std::max(widest, MinorSemiAxis(e));
    }
    if (widest > b + 1e-12 && wider++ == 0 && first->empty()) {
      std::ostringstream msg;
      msg << Describe(s) << ", leg " << i << " of " << r.waypoints.size() << ": b = " << b
          << " m, an ellipse holding both ends has b = " << widest << " m";
      *first = msg.str();
    }
    from = to;
  }
  return wider;
}

void ExpectRandomQueriesPutEachLegInTheWidestEllipseHoldingItsEnds(const TestMap& t) {
  SCOPED_TRACE(t.name);
  const OfflineMap& map = *t.map;
  const std::vector<RouteSample>& samples = SamplesOf(t);
  int legs = 0, wider = 0, routes = 0;
  std::string first;
  for (const RouteSample& s : samples) {
    const int w = LegsWithAWiderHolder(map, s, &first);
    wider += w;
    routes += w > 0;
    legs += int(s.query.route.waypoints.size());
  }
  RecordFigure(Figure(t, "legs"), legs);
  RecordFigure(Figure(t, "legs_with_a_wider_holder"), wider);
  RecordFigure(Figure(t, "routes_with_a_wider_holder"), routes);
  EXPECT_EQ(wider, 0) << wider << " of " << legs << " legs (in " << routes
                      << " routes) have a wider ellipse holding both of their ends; first "
                      << first;
}

TEST_F(OfflineMapRouteTest, RandomQueriesPutEachLegInTheWidestEllipseHoldingItsEnds) {
  for (const TestMap& t : MapsAndCommitted())
    ExpectRandomQueriesPutEachLegInTheWidestEllipseHoldingItsEnds(t);
}

TEST_F(OfflineMapRouteSharedData, RandomQueriesPutEachLegInTheWidestEllipseHoldingItsEnds) {
  ExpectRandomQueriesPutEachLegInTheWidestEllipseHoldingItsEnds(Depot());
}

// A straight corridor 3 m wide (2.5 m once inflated by 0.25 m) and 38 m long:
// the cover has fat ellipses across it (b up to 1.25 m would fit), and a
// route along the centre line takes only those, never a sliver along a wall.
// Measured: every leg of the four routes is in an ellipse of b = 1.18 m, the
// widest of the cover; the 0.8 m bound leaves room for another cover, and is
// eight times the 0.1 m slivers the legs took before.
TEST_F(OfflineMapRouteTest, RouteAlongAStraightCorridorUsesOnlyWideEllipses) {
  OccupancyGrid g = Solid(40.0, 6.0);
  Fill(&g, 1.0, 1.5, 39.0, 4.5);
  const OfflineMap map(g, OfflineMapParams{});
  double widest = 0.0;
  for (const Ellipse& e : map.ellipses()) widest = std::max(widest, MinorSemiAxis(e));
  ASSERT_GE(widest, 1.0) << "no fat ellipse across the corridor";
  double min_b = std::numeric_limits<double>::infinity();
  int legs = 0;
  const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> ends = {
      {{3.0, 3.0}, {37.0, 3.0}},
      {{37.0, 3.0}, {3.0, 3.0}},
      {{2.5, 3.3}, {36.0, 2.7}},
      {{10.0, 3.0}, {30.0, 3.0}}};
  for (const auto& [start, goal] : ends) {
    RouteSample s;
    s.start = start;
    s.goal = goal;
    s.query = map.Query(start, goal);
    SCOPED_TRACE(Describe(s));
    ExpectSoundLegs(map, s);
    double b = std::numeric_limits<double>::infinity();
    ExpectLegsHoldTheirEnds(map, s, &b);
    for (size_t i = 0; i < s.query.route.ellipses.size(); ++i) {
      EXPECT_GE(MinorSemiAxis(s.query.route.ellipses[i]), 0.8) << "leg " << i;
    }
    // Along a straight corridor the route is nearly straight.
    EXPECT_LE(s.query.length_m, 1.02 * (goal - start).norm());
    min_b = std::min(min_b, b);
    legs += int(s.query.route.ellipses.size());
  }
  RecordFigure("ellipses", map.ellipses().size());
  RecordFigure("widest_b_m", widest);
  RecordFigure("legs_in_4_routes", legs);
  RecordFigure("narrowest_leg_b_m", min_b);
}

// The simple scene's routes (from its person's and its UAV's start to its
// exit) on the committed map: every leg is in an ellipse of minor semi-axis
// b >= 0.5 m, none in a sliver along a wall. Measured: 9 legs from the
// person's start, the narrowest b = 0.87 m, and 8 from the UAV's, 0.80 m.
TEST_F(OfflineMapRouteTest, SimpleSceneRouteHasNoNarrowLeg) {
  const TestMap& t = CommittedMap("simple");
  const std::pair<std::string, Eigen::Vector2d> starts[] = {{"person", {1.5, 13.0}},
                                                            {"uav", {3.0, 13.0}}};
  for (const auto& [who, start] : starts) {
    RouteSample s;
    s.start = start;
    s.goal = {52.0, 36.7};
    s.query = t.map->Query(s.start, s.goal);
    SCOPED_TRACE(Describe(s));
    ExpectSoundLegs(*t.map, s);
    double min_b = std::numeric_limits<double>::infinity();
    ExpectLegsHoldTheirEnds(*t.map, s, &min_b);
    for (size_t i = 0; i < s.query.route.ellipses.size(); ++i) {
      EXPECT_GE(MinorSemiAxis(s.query.route.ellipses[i]), 0.5) << "leg " << i;
    }
    RecordFigure(who + ".legs", s.query.route.ellipses.size());
    RecordFigure(who + ".length_m", s.query.length_m);
    RecordFigure(who + ".narrowest_leg_b_m", min_b);
  }
}

// A closet sealed off from a room, 0.6 m square: two free cells a side once
// inflated, too thin for an ellipse of its own. Nothing outside it can be
// reached from it.
TEST_F(OfflineMapRouteTest, SealedClosetWithoutAnEllipseIsUnreachable) {
  OccupancyGrid g = Solid(12.0, 10.0);
  Fill(&g, 1.0, 1.0, 9.0, 9.0);
  Fill(&g, 10.3, 4.0, 10.9, 4.6);
  const OfflineMap map(g, OfflineMapParams{});
  const Eigen::Vector2d closet(10.6, 4.3), room(5.0, 5.0);
  ASSERT_FALSE(map.BlockedAt(closet));
  ASSERT_FALSE(Covered(map, closet));
  const RouteQuery out = map.Query(closet, room);
  EXPECT_STREQ(ToString(out.status), "unreachable")
      << "with " << out.route.waypoints.size() << " waypoints";
  const RouteQuery in = map.Query(room, closet);
  EXPECT_STREQ(ToString(in.status), "unreachable")
      << "with " << in.route.waypoints.size() << " waypoints";
}

// The same on depot: its free pockets that hold no ellipse and are cut off
// (8-connected) from everything else cannot reach the main floor.
TEST_F(OfflineMapRouteSharedData, DepotPocketsWithoutAnEllipseAreUnreachable) {
  const OfflineMap& map = *Depot().map;
  const OccupancyGrid& g = map.grid();
  int count = 0;
  const std::vector<int> label = FreeComponents(map, &count, /*eight=*/true);
  std::vector<int> size(count, 0), covered(count, 0), cell(count, -1);
  for (int i = 0; i < int(label.size()); ++i) {
    if (label[i] < 0) continue;
    ++size[label[i]];
    covered[label[i]] += map.OwnerOf(i % g.width, i / g.width) >= 0;
    if (cell[label[i]] < 0) cell[label[i]] = i;
  }
  const int main = int(std::max_element(size.begin(), size.end()) - size.begin());
  const Eigen::Vector2d floor = g.CellCenter(cell[main] % g.width, cell[main] / g.width);
  int pockets = 0, routed = 0;
  std::string first;
  for (int c = 0; c < count; ++c) {
    if (covered[c]) continue;
    ++pockets;
    const Eigen::Vector2d p = g.CellCenter(cell[c] % g.width, cell[c] / g.width);
    const RouteQuery q = map.Query(p, floor);
    if (q.status != RouteStatus::kUnreachable && routed++ == 0) {
      std::ostringstream msg;
      msg << "a pocket of " << size[c] << " cells at (" << p.x() << ", " << p.y() << ") gets "
          << ToString(q.status) << " to (" << floor.x() << ", " << floor.y() << ")";
      first = msg.str();
    }
  }
  RecordFigure("pockets_without_an_ellipse", pockets);
  RecordFigure("pockets_routed", routed);
  EXPECT_EQ(routed, 0) << routed << " of " << pockets << " sealed pockets are routed; first "
                       << first;
}

void ExpectOneLine(const RouteQuery& q, RouteStatus status, const std::string& names,
                   const std::string& problem) {
  EXPECT_STREQ(ToString(q.status), ToString(status)) << q.message;
  EXPECT_FALSE(q.message.empty());
  EXPECT_EQ(q.message.find('\n'), std::string::npos) << q.message;
  EXPECT_NE(q.message.find(names), std::string::npos) << q.message;
  EXPECT_NE(q.message.find(problem), std::string::npos) << q.message;
  EXPECT_TRUE(q.route.waypoints.empty());
}

TEST_F(OfflineMapRouteTest, BadQueriesGetAStatusAndAOneLineMessage) {
  const OfflineMap& map = *MapNamed("two rooms").map;
  const Eigen::Vector2d a(5.0, 5.0), a2(3.0, 7.0), b(15.0, 5.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ASSERT_EQ(map.Query(a, a2).status, RouteStatus::kOk);
  ExpectOneLine(map.Query({-0.5, 5.0}, a), RouteStatus::kStartOutsideMap, "start", "outside");
  ExpectOneLine(map.Query({5.0, 10.2}, a), RouteStatus::kStartOutsideMap, "start", "outside");
  ExpectOneLine(map.Query({nan, 5.0}, a), RouteStatus::kStartOutsideMap, "start", "outside");
  ExpectOneLine(map.Query(a, {20.0, 5.0}), RouteStatus::kGoalOutsideMap, "goal", "outside");
  ExpectOneLine(map.Query(a, {5.0, -1e-9}), RouteStatus::kGoalOutsideMap, "goal", "outside");
  // In the wall between the rooms, and in free cells within the UAV radius.
  ExpectOneLine(map.Query({10.0, 5.0}, a), RouteStatus::kStartBlocked, "start", "obstacle");
  ExpectOneLine(map.Query({9.35, 5.0}, a), RouteStatus::kStartBlocked, "start", "radius");
  ExpectOneLine(map.Query(a, {10.0, 5.0}), RouteStatus::kGoalBlocked, "goal", "obstacle");
  ExpectOneLine(map.Query(a, {1.15, 5.0}), RouteStatus::kGoalBlocked, "goal", "radius");
  // The start is checked first.
  ExpectOneLine(map.Query({-1.0, 5.0}, {10.0, 5.0}), RouteStatus::kStartOutsideMap, "start",
                "outside");
  // Another room with no door.
  const RouteQuery q = map.Query(a, b);
  ExpectOneLine(q, RouteStatus::kUnreachable, "start (5, 5)", "reached");
  EXPECT_NE(q.message.find("goal (15, 5)"), std::string::npos) << q.message;
  for (RouteStatus s :
       {RouteStatus::kOk, RouteStatus::kStartOutsideMap, RouteStatus::kStartBlocked,
        RouteStatus::kGoalOutsideMap, RouteStatus::kGoalBlocked, RouteStatus::kUnreachable}) {
    EXPECT_GT(std::string(ToString(s)).size(), 0u);
  }
}

// ---------------------------------------------------------------- bad input

std::string ConstructionError(const OccupancyGrid& grid, const OfflineMapParams& params) {
  try {
    OfflineMap map(grid, params);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(OfflineMapInputTest, MapWithoutFreeSpaceThrows) {
  const OccupancyGrid occupied = Solid(5.0, 5.0);
  EXPECT_NE(ConstructionError(occupied, {}).find("no free cell"), std::string::npos);
  OccupancyGrid unknown = Solid(5.0, 5.0);
  std::fill(unknown.cells.begin(), unknown.cells.end(), OccupancyGrid::kUnknown);
  EXPECT_NE(ConstructionError(unknown, {}).find("no free cell"), std::string::npos);
  // A corridor 0.4 m wide: every free cell is within 0.25 m of a wall.
  OccupancyGrid thin = Solid(6.0, 3.0);
  Fill(&thin, 1.0, 1.3, 5.0, 1.7);
  EXPECT_NE(ConstructionError(thin, {}).find("no free cell"), std::string::npos);
  // A 1.2 m room is fine with the default radius but not with 0.7 m.
  OccupancyGrid room = Solid(3.0, 3.0);
  Fill(&room, 0.9, 0.9, 2.1, 2.1);
  EXPECT_EQ(ConstructionError(room, {}), "");
  OfflineMapParams wide;
  wide.uav_radius_m = 0.7;
  EXPECT_NE(ConstructionError(room, wide).find("no free cell"), std::string::npos);
}

TEST(OfflineMapInputTest, MalformedGridThrows) {
  OccupancyGrid g = Solid(3.0, 3.0);
  Fill(&g, 0.5, 0.5, 2.5, 2.5);
  OccupancyGrid zero_res = g;
  zero_res.resolution = 0.0;
  EXPECT_NE(ConstructionError(zero_res, {}), "");
  OccupancyGrid nan_res = g;
  nan_res.resolution = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(ConstructionError(nan_res, {}), "");
  OccupancyGrid short_cells = g;
  short_cells.cells.pop_back();
  EXPECT_NE(ConstructionError(short_cells, {}), "");
  EXPECT_NE(ConstructionError(OccupancyGrid(), {}), "");
}

TEST(OfflineMapInputTest, BadParametersThrowNamingTheField) {
  OccupancyGrid g = Solid(4.0, 4.0);
  Fill(&g, 0.5, 0.5, 3.5, 3.5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* field;
    void (*set)(OfflineMapParams*, double);
    double value;
  };
  const Case cases[] = {
      {"uav_radius", [](OfflineMapParams* p, double v) { p->uav_radius_m = v; }, -0.1},
      {"uav_radius", [](OfflineMapParams* p, double v) { p->uav_radius_m = v; }, nan},
      {"uav_radius", [](OfflineMapParams* p, double v) { p->uav_radius_m = v; }, inf},
      {"cover.max_semi_axis", [](OfflineMapParams* p, double v) { p->cover.max_semi_axis_m = v; },
       0.0},
      {"cover.max_semi_axis", [](OfflineMapParams* p, double v) { p->cover.max_semi_axis_m = v; },
       nan},
      {"cover.coverage_goal", [](OfflineMapParams* p, double v) { p->cover.coverage_goal = v; },
       1.5},
      {"cover.coverage_goal", [](OfflineMapParams* p, double v) { p->cover.coverage_goal = v; },
       0.0},
      {"cover.min_seed_clearance",
       [](OfflineMapParams* p, double v) { p->cover.min_seed_clearance_cells = v; }, 0.5},
      {"extra_node_depth", [](OfflineMapParams* p, double v) { p->extra_node_depth = v; }, nan},
      {"extra_node_depth", [](OfflineMapParams* p, double v) { p->extra_node_depth = v; }, -1.0},
      {"turns.min_spur", [](OfflineMapParams* p, double v) { p->turns.min_spur_m = v; }, -1.0},
      {"turns.min_bend_deg", [](OfflineMapParams* p, double v) { p->turns.min_bend_deg = v; }, 0.0},
      {"turns.simplify", [](OfflineMapParams* p, double v) { p->turns.simplify_m = v; }, nan},
  };
  for (const Case& c : cases) {
    OfflineMapParams p;
    c.set(&p, c.value);
    const std::string error = ConstructionError(g, p);
    EXPECT_NE(error.find(c.field), std::string::npos)
        << c.field << " = " << c.value << ": \"" << error << "\"";
    EXPECT_THROW(p.Validate(), std::invalid_argument) << c.field << " = " << c.value;
  }
  EXPECT_NO_THROW(OfflineMapParams{}.Validate());
}

TEST(OfflineMapInputTest, BadNarrowPenaltyOrWideThrowsNamingTheField) {
  OccupancyGrid g = Solid(4.0, 4.0);
  Fill(&g, 0.5, 0.5, 3.5, 3.5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double v : {-1e-9, -1.0, nan, inf}) {
    OfflineMapParams p;
    p.narrow_penalty = v;
    const std::string error = ConstructionError(g, p);
    EXPECT_NE(error.find("narrow_penalty"), std::string::npos) << v << ": \"" << error << "\"";
    EXPECT_THROW(p.Validate(), std::invalid_argument) << "narrow_penalty " << v;
  }
  // The message names wide_m as "wide", as uav_radius_m is "uav_radius".
  for (double v : {0.0, -1.0, nan, inf}) {
    OfflineMapParams p;
    p.wide_m = v;
    const std::string error = ConstructionError(g, p);
    EXPECT_NE(error.find("parameter wide "), std::string::npos) << v << ": \"" << error << "\"";
    EXPECT_THROW(p.Validate(), std::invalid_argument) << "wide_m " << v;
  }
  OfflineMapParams ok;
  ok.narrow_penalty = 0.0;
  ok.wide_m = 1e-3;
  EXPECT_NO_THROW(ok.Validate());
  EXPECT_EQ(ConstructionError(g, ok), "");
}

// narrow_penalty 0 is the paper's plain shortest path: every edge costs its
// length.
TEST(OfflineMapInputTest, NoNarrowPenaltyMakesEdgeCostsTheLengths) {
  OfflineMapParams p;
  p.narrow_penalty = 0.0;
  const OfflineMap map(LCorridor(), p);
  ASSERT_FALSE(map.edges().empty());
  for (const RouteEdge& e : map.edges()) EXPECT_EQ(e.cost, e.length);
  const OfflineMap penalised(LCorridor(), OfflineMapParams{});
  ASSERT_EQ(penalised.edges().size(), map.edges().size());
  int dearer = 0;
  for (const RouteEdge& e : penalised.edges()) {
    EXPECT_GE(e.cost, e.length);
    EXPECT_LE(e.cost, (1.0 + OfflineMapParams{}.narrow_penalty) * e.length + 1e-12);
    dearer += e.cost > e.length;
  }
  EXPECT_GT(dearer, 0);
}

// ---------------------------------------------------------------- turning points

std::map<TurnType, int> CountTurns(const OfflineMap& map) {
  std::map<TurnType, int> n;
  for (const TurningPoint& t : map.turns()) ++n[t.type];
  return n;
}

// Each turn's type follows from its ways on, and it lies in the map; the
// counts per type go to the report.
void ExpectTurnsAreTyped(const TestMap& m) {
  SCOPED_TRACE(m.name);
  const OfflineMap& map = *m.map;
  std::map<TurnType, int> n = CountTurns(map);
  RecordFigure(Figure(m, "quarter_turns"), n[TurnType::kQuarter]);
  RecordFigure(Figure(m, "T_turns"), n[TurnType::kT]);
  RecordFigure(Figure(m, "cross_turns"), n[TurnType::kCross]);
  RecordFigure(Figure(m, "other_turns"), n[TurnType::kOther]);
  for (size_t i = 0; i < map.turns().size(); ++i) {
    const TurningPoint& t = map.turns()[i];
    EXPECT_EQ(t.type, t.ways_on <= 1   ? TurnType::kQuarter
                      : t.ways_on == 2 ? TurnType::kT
                      : t.ways_on == 3 ? TurnType::kCross
                                       : TurnType::kOther)
        << "turn " << i;
    const Eigen::Vector2i c = map.grid().CellOf(t.position);
    EXPECT_TRUE(map.grid().InBounds(c.x(), c.y())) << "turn " << i;
  }
}

TEST_F(OfflineMapTurnsTest, MazeHasQuarterTAndCrossTurns) {
  ExpectTurnsAreTyped(MapNamed("maze"));
  std::map<TurnType, int> maze = CountTurns(*MapNamed("maze").map);
  EXPECT_GT(maze[TurnType::kQuarter], 0);
  EXPECT_GT(maze[TurnType::kT], 0);
  EXPECT_GT(maze[TurnType::kCross], 0);
}

TEST_F(OfflineMapTurnsSharedData, DepotTurnsAreReported) {
  ExpectTurnsAreTyped(Depot());
}

TEST_F(OfflineMapTurnsTest, ContextSumCountsTurnsWithinTheRadius) {
  const OfflineMap& map = *MapNamed("maze").map;
  ASSERT_FALSE(map.turns().empty());
  const double w[4] = {1.0, 1e3, 1e6, 1e9};  // a sum of these decodes the counts
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> coord(0.0, 54.0), radius(0.5, 12.0);
  int nonzero = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d p(coord(rng), coord(rng));
    const double r = radius(rng);
    double want = 0.0;
    for (const TurningPoint& t : map.turns()) {
      if ((t.position - p).norm() <= r) want += w[static_cast<int>(t.type)];
    }
    EXPECT_EQ(map.ContextSum(p, r, w), want) << "at " << p.transpose() << " radius " << r;
    nonzero += want > 0;
  }
  EXPECT_GT(nonzero, 50);
  const double all[4] = {1.0, 1.0, 1.0, 1.0};
  EXPECT_EQ(map.ContextSum({27.0, 27.0}, 1e3, all), double(map.turns().size()));
  EXPECT_EQ(map.ContextSum({27.0, 27.0}, 0.0, all),
            double(std::count_if(map.turns().begin(), map.turns().end(), [](const auto& t) {
              return t.position == Eigen::Vector2d(27.0, 27.0);
            })));
}

// ---------------------------------------------------------------- determinism

TEST_F(OfflineMapInvariantsSharedData, DepotBuildsTheSameTwice) {
  const OfflineMap& a = *Depot().map;
  const OfflineMap b(engine::LoadMapServerMap(kDepotYaml), OfflineMapParams{});
  ASSERT_EQ(a.ellipses().size(), b.ellipses().size());
  for (size_t i = 0; i < a.ellipses().size(); ++i) {
    EXPECT_EQ(a.ellipses()[i].center, b.ellipses()[i].center) << "ellipse " << i;
    EXPECT_EQ(a.ellipses()[i].shape, b.ellipses()[i].shape) << "ellipse " << i;
  }
  ASSERT_EQ(a.nodes().size(), b.nodes().size());
  for (size_t i = 0; i < a.nodes().size(); ++i) {
    EXPECT_EQ(a.nodes()[i].position, b.nodes()[i].position) << "node " << i;
    EXPECT_EQ(a.nodes()[i].ellipse_a, b.nodes()[i].ellipse_a) << "node " << i;
    EXPECT_EQ(a.nodes()[i].ellipse_b, b.nodes()[i].ellipse_b) << "node " << i;
    EXPECT_EQ(a.nodes()[i].depth, b.nodes()[i].depth) << "node " << i;
  }
  ASSERT_EQ(a.edges().size(), b.edges().size());
  for (size_t i = 0; i < a.edges().size(); ++i) {
    EXPECT_EQ(a.edges()[i].from, b.edges()[i].from) << "edge " << i;
    EXPECT_EQ(a.edges()[i].to, b.edges()[i].to) << "edge " << i;
    EXPECT_EQ(a.edges()[i].ellipse, b.edges()[i].ellipse) << "edge " << i;
  }
  ASSERT_EQ(a.turns().size(), b.turns().size());
  for (size_t i = 0; i < a.turns().size(); ++i) {
    EXPECT_EQ(a.turns()[i].position, b.turns()[i].position) << "turn " << i;
    EXPECT_EQ(a.turns()[i].type, b.turns()[i].type) << "turn " << i;
  }
  EXPECT_EQ(a.coverage(), b.coverage());
  EXPECT_EQ(a.components(), b.components());
  // And so do its queries.
  const RouteQuery qa = a.Query({3.0, 3.0}, {25.0, 12.0}), qb = b.Query({3.0, 3.0}, {25.0, 12.0});
  EXPECT_EQ(qa.status, qb.status);
  EXPECT_EQ(qa.route.waypoints, qb.route.waypoints);
}

}  // namespace
}  // namespace evacsim::guidance
