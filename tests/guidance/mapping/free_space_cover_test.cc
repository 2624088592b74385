// The free-space cover on its own: obstacle-free ellipses grown on the
// distance transform, their owners, the coverage and the parameters.
#include "guidance/mapping/free_space_cover.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "guidance/mapping/distance_transform.h"

namespace evacsim::guidance {
namespace {

// An occupied grid of w_m x h_m metres.
OccupancyGrid Solid(double w_m, double h_m, double res, const Eigen::Vector2d& origin) {
  return OccupancyGrid(int(std::lround(w_m / res)), int(std::lround(h_m / res)), res, origin,
                       OccupancyGrid::kOccupied);
}

// Sets the cells whose centres are in [x0, x1) x [y0, y1) (map frame).
void Fill(OccupancyGrid* g, double x0, double y0, double x1, double y1,
          std::uint8_t value = OccupancyGrid::kFree) {
  for (int y = 0; y < g->height; ++y) {
    for (int x = 0; x < g->width; ++x) {
      const Eigen::Vector2d c = g->CellCenter(x, y);
      if (c.x() >= x0 && c.x() < x1 && c.y() >= y0 && c.y() < y1) g->at(x, y) = value;
    }
  }
}

void Disc(OccupancyGrid* g, const Eigen::Vector2d& centre, double r, std::uint8_t value) {
  for (int y = 0; y < g->height; ++y) {
    for (int x = 0; x < g->width; ++x) {
      if ((g->CellCenter(x, y) - centre).norm() <= r) g->at(x, y) = value;
    }
  }
}

// What OfflineMap hands the cover: cells within radius of an obstacle are
// blocked; the clearance is capped by the distance to the border.
struct Inflated {
  std::vector<bool> blocked;
  std::vector<double> clearance;
};

Inflated Inflate(const OccupancyGrid& g, double radius_m) {
  const size_t n = g.cells.size();
  std::vector<bool> obstacle(n);
  for (size_t i = 0; i < n; ++i) obstacle[i] = g.cells[i] != OccupancyGrid::kFree;
  const std::vector<double> d = DistanceToSites(obstacle, g.width, g.height);
  Inflated out;
  out.blocked.resize(n);
  for (size_t i = 0; i < n; ++i) out.blocked[i] = obstacle[i] || d[i] <= radius_m / g.resolution;
  out.clearance = DistanceToSites(out.blocked, g.width, g.height);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      double& c = out.clearance[size_t(y) * g.width + x];
      c = std::min({c, x + 1.0, y + 1.0, double(g.width - x), double(g.height - y)});
    }
  }
  return out;
}

// A 12 x 9 m room with pillars, a half wall and an unknown patch, at 5 cm
// and with an origin away from zero.
OccupancyGrid Room() {
  OccupancyGrid g = Solid(12.0, 9.0, 0.05, {-3.2, 1.7});
  Fill(&g, -2.9, 2.0, 8.5, 10.4);
  Disc(&g, {0.0, 5.0}, 0.6, OccupancyGrid::kOccupied);
  Disc(&g, {4.0, 7.5}, 0.3, OccupancyGrid::kOccupied);
  Fill(&g, 2.0, 2.0, 2.3, 6.0, OccupancyGrid::kOccupied);
  Fill(&g, 6.0, 3.0, 7.5, 4.0, OccupancyGrid::kUnknown);
  return g;
}

double SemiMajor(const Ellipse& e) {
  return 1.0 /
         std::sqrt(
             Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(e.shape).eigenvalues().minCoeff());
}
double SemiMinor(const Ellipse& e) {
  return 1.0 /
         std::sqrt(
             Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(e.shape).eigenvalues().maxCoeff());
}

// Per cell, the first ellipse (in order) whose map-frame form holds the
// cell centre, or -1.
std::vector<int> FirstHolder(const OccupancyGrid& g, const std::vector<Ellipse>& ellipses) {
  std::vector<int> first(g.cells.size(), -1);
  for (int e = int(ellipses.size()) - 1; e >= 0; --e) {
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        if (ellipses[e].Level(g.CellCenter(x, y)) <= 1.0) first[size_t(y) * g.width + x] = e;
      }
    }
  }
  return first;
}

void ExpectSoundCover(const OccupancyGrid& g, const Inflated& in, const Cover& cover) {
  ASSERT_EQ(cover.owner.size(), g.cells.size());
  const std::vector<int> first = FirstHolder(g, cover.ellipses);
  size_t free_cells = 0, covered = 0, blocked_inside = 0, owner_mismatch = 0;
  for (size_t i = 0; i < g.cells.size(); ++i) {
    if (in.blocked[i]) {
      blocked_inside += first[i] >= 0;
      EXPECT_EQ(cover.owner[i], -1) << "blocked cell " << i << " has an owner";
      continue;
    }
    ++free_cells;
    covered += first[i] >= 0;
    owner_mismatch += first[i] != cover.owner[i];
  }
  EXPECT_EQ(blocked_inside, 0u) << "blocked cell centres inside an ellipse";
  EXPECT_EQ(owner_mismatch, 0u) << "cells whose owner is not the first ellipse holding them";
  ASSERT_GT(free_cells, 0u);
  EXPECT_NEAR(cover.coverage, double(covered) / free_cells, 1e-12);
  for (size_t e = 0; e < cover.ellipses.size(); ++e) {
    EXPECT_TRUE(IsWellFormed(cover.ellipses[e])) << "ellipse " << e;
  }
}

TEST(FreeSpaceCoverTest, RoomWithPillarsIsCoveredSoundly) {
  const OccupancyGrid g = Room();
  const Inflated in = Inflate(g, 0.25);
  const Cover cover = CoverFreeSpace(g, in.blocked, in.clearance, CoverParams{});
  ASSERT_FALSE(cover.ellipses.empty());
  ExpectSoundCover(g, in, cover);
  EXPECT_GE(cover.coverage, 0.9);
}

TEST(FreeSpaceCoverTest, IsDeterministic) {
  const OccupancyGrid g = Room();
  const Inflated in = Inflate(g, 0.25);
  const Cover a = CoverFreeSpace(g, in.blocked, in.clearance, CoverParams{});
  const Cover b = CoverFreeSpace(g, in.blocked, in.clearance, CoverParams{});
  ASSERT_EQ(a.ellipses.size(), b.ellipses.size());
  for (size_t e = 0; e < a.ellipses.size(); ++e) {
    EXPECT_EQ(a.ellipses[e].center, b.ellipses[e].center) << "ellipse " << e;
    EXPECT_EQ(a.ellipses[e].shape, b.ellipses[e].shape) << "ellipse " << e;
  }
  EXPECT_EQ(a.owner, b.owner);
  EXPECT_EQ(a.coverage, b.coverage);
}

// Seeds are the uncovered cells of largest clearance, in order; each
// ellipse is centred on its seed's centre with a minor axis within the
// seed's clearance.
TEST(FreeSpaceCoverTest, EllipsesGrowFromSeedsOfDecreasingClearance) {
  const OccupancyGrid g = Room();
  const Inflated in = Inflate(g, 0.25);
  CoverParams params;
  const Cover cover = CoverFreeSpace(g, in.blocked, in.clearance, params);
  double max_clearance = 0.0;
  for (size_t i = 0; i < in.clearance.size(); ++i) {
    if (!in.blocked[i]) max_clearance = std::max(max_clearance, in.clearance[i]);
  }
  double previous = std::numeric_limits<double>::infinity();
  for (size_t e = 0; e < cover.ellipses.size(); ++e) {
    const Ellipse& el = cover.ellipses[e];
    const Eigen::Vector2i c = g.CellOf(el.center);
    ASSERT_TRUE(g.InBounds(c.x(), c.y())) << "ellipse " << e;
    EXPECT_LT((g.CellCenter(c.x(), c.y()) - el.center).norm(), 1e-9) << "ellipse " << e;
    const size_t i = size_t(c.y()) * g.width + c.x();
    EXPECT_FALSE(in.blocked[i]) << "ellipse " << e;
    const double r = in.clearance[i];
    EXPECT_GE(r, params.min_seed_clearance_cells) << "ellipse " << e;
    EXPECT_LE(r, previous) << "ellipse " << e << ": seeds out of clearance order";
    EXPECT_LE(SemiMinor(el), r * g.resolution + 1e-9) << "ellipse " << e;
    if (e == 0) {
      EXPECT_EQ(r, max_clearance);
    }
    previous = r;
  }
}

TEST(FreeSpaceCoverTest, LongCorridorGetsLongEllipsesCappedByMaxSemiAxis) {
  OccupancyGrid g = Solid(42.0, 5.0, 0.1, {0.0, 0.0});
  Fill(&g, 1.0, 1.0, 41.0, 4.0);  // 40 x 3 m
  const Inflated in = Inflate(g, 0.25);
  for (double cap : {8.0, 3.0}) {
    SCOPED_TRACE(::testing::Message() << "max_semi_axis_m " << cap);
    CoverParams params;
    params.max_semi_axis_m = cap;
    const Cover cover = CoverFreeSpace(g, in.blocked, in.clearance, params);
    ExpectSoundCover(g, in, cover);
    EXPECT_GE(cover.coverage, 0.9);
    // A corridor needs at least its length over the longest ellipse.
    EXPECT_GE(cover.ellipses.size(), size_t(std::floor(40.0 / (2.0 * cap))));
    for (const Ellipse& e : cover.ellipses) EXPECT_LE(SemiMajor(e), cap + 1e-9);
    // The longest lies along the corridor and reaches the cap. (The first
    // is a disc: its seed, the first cell of largest clearance, is next to
    // the dead end at x = 1, and a centred ellipse cannot reach past it.)
    const Ellipse& longest = *std::max_element(
        cover.ellipses.begin(), cover.ellipses.end(),
        [](const Ellipse& a, const Ellipse& b) { return SemiMajor(a) < SemiMajor(b); });
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(longest.shape);
    const Eigen::Vector2d major = eig.eigenvectors().col(0);  // smallest eigenvalue
    EXPECT_GT(std::abs(major.x()), std::cos(M_PI / 16) - 1e-9) << major.transpose();
    EXPECT_GT(SemiMajor(longest), 0.9 * 0.98 * cap);
    EXPECT_GT(SemiMajor(longest), 2.0 * SemiMinor(longest));
  }
}

// The cover stops as soon as the goal is met: without its last ellipse it
// would fall short.
TEST(FreeSpaceCoverTest, StopsOnceTheCoverageGoalIsMet) {
  const OccupancyGrid g = Room();
  const Inflated in = Inflate(g, 0.25);
  const Cover full = CoverFreeSpace(g, in.blocked, in.clearance, CoverParams{});
  CoverParams half;
  half.coverage_goal = 0.5;
  const Cover cover = CoverFreeSpace(g, in.blocked, in.clearance, half);
  ExpectSoundCover(g, in, cover);
  ASSERT_FALSE(cover.ellipses.empty());
  EXPECT_GE(cover.coverage, 0.5);
  EXPECT_LT(cover.ellipses.size(), full.ellipses.size());
  std::vector<Ellipse> fewer(cover.ellipses.begin(), cover.ellipses.end() - 1);
  const std::vector<int> first = FirstHolder(g, fewer);
  size_t free_cells = 0, covered = 0;
  for (size_t i = 0; i < first.size(); ++i) {
    if (in.blocked[i]) continue;
    ++free_cells;
    covered += first[i] >= 0;
  }
  EXPECT_LT(double(covered) / free_cells, 0.5);
  // The ellipses are the same as the first ones of the full cover.
  for (size_t e = 0; e < cover.ellipses.size(); ++e) {
    EXPECT_EQ(cover.ellipses[e].center, full.ellipses[e].center) << "ellipse " << e;
  }
}

TEST(FreeSpaceCoverTest, ThinSliversGetNoSeed) {
  // A 2 m room and a corridor whose free part is two cells wide: its cells
  // have clearance 1, below min_seed_clearance_cells, so it gets no ellipse
  // of its own.
  OccupancyGrid g = Solid(10.0, 4.0, 0.1, {0.0, 0.0});
  Fill(&g, 0.5, 1.0, 2.5, 3.0);
  Fill(&g, 2.5, 1.7, 9.5, 2.3);  // 6 cells, 2 after inflating by 0.25 m
  const Inflated in = Inflate(g, 0.25);
  const Cover cover = CoverFreeSpace(g, in.blocked, in.clearance, CoverParams{});
  ExpectSoundCover(g, in, cover);
  for (const Ellipse& e : cover.ellipses) EXPECT_LT(e.center.x(), 2.5) << e.center.transpose();
  CoverParams strict;
  strict.min_seed_clearance_cells = 1000.0;
  const Cover none = CoverFreeSpace(g, in.blocked, in.clearance, strict);
  EXPECT_TRUE(none.ellipses.empty());
  EXPECT_EQ(none.coverage, 0.0);
  EXPECT_TRUE(std::all_of(none.owner.begin(), none.owner.end(), [](int o) { return o == -1; }));
}

TEST(FreeSpaceCoverTest, RandomForestIsCoveredSoundly) {
  OccupancyGrid g = Solid(16.0, 16.0, 0.1, {5.0, -8.0});
  Fill(&g, 5.5, -7.5, 20.5, 7.5);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(6.0, 20.0), y(-7.0, 7.0), r(0.15, 0.6);
  for (int i = 0; i < 30; ++i) Disc(&g, {x(rng), y(rng)}, r(rng), OccupancyGrid::kOccupied);
  const Inflated in = Inflate(g, 0.25);
  const Cover cover = CoverFreeSpace(g, in.blocked, in.clearance, CoverParams{});
  ExpectSoundCover(g, in, cover);
  EXPECT_GE(cover.coverage, 0.9);
}

}  // namespace
}  // namespace evacsim::guidance
