// Turning points on hand-built corridors 3 m wide at 0.1 m: corners,
// T-junctions, crossings and rooms with many exits.
#include "guidance/mapping/turning_points.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "guidance/mapping/distance_transform.h"
#include "guidance/mapping/offline_map.h"
#include "tests/guidance/test_maps.h"

namespace evacsim::guidance {
namespace {

using test_support::Crossing;
using test_support::Fill;
using test_support::LCorridor;
using test_support::Solid;
using test_support::TJunction;

constexpr double kRes = 0.1;

// Inflated by the default UAV radius, as OfflineMap does before it looks
// for turning points.
std::vector<TurningPoint> Turns(const OccupancyGrid& g, const TurnParams& params = {}) {
  const size_t n = g.cells.size();
  std::vector<bool> obstacle(n), blocked(n);
  for (size_t i = 0; i < n; ++i) obstacle[i] = g.cells[i] != OccupancyGrid::kFree;
  const std::vector<double> d = DistanceToSites(obstacle, g.width, g.height);
  for (size_t i = 0; i < n; ++i) blocked[i] = obstacle[i] || d[i] <= 0.25 / g.resolution;
  std::vector<double> clearance = DistanceToSites(blocked, g.width, g.height);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      double& c = clearance[size_t(y) * g.width + x];
      c = std::min({c, x + 1.0, y + 1.0, double(g.width - x), double(g.height - y)});
    }
  }
  return FindTurningPoints(g, blocked, clearance, params);
}

std::string Describe(const std::vector<TurningPoint>& turns) {
  std::ostringstream out;
  out << turns.size() << " turns:";
  for (const TurningPoint& t : turns) {
    out << " " << ToString(t.type) << "(" << t.ways_on << ") at (" << t.position.x() << ", "
        << t.position.y() << ")";
  }
  return out.str();
}

void ExpectOneTurn(const std::vector<TurningPoint>& turns, TurnType type, int ways_on,
                   const Eigen::Vector2d& near) {
  ASSERT_EQ(turns.size(), 1u) << Describe(turns);
  EXPECT_EQ(turns[0].type, type) << Describe(turns);
  EXPECT_EQ(turns[0].ways_on, ways_on) << Describe(turns);
  EXPECT_LT((turns[0].position - near).norm(), 2.0) << Describe(turns);
}

OccupancyGrid Straight() {
  OccupancyGrid g = Solid(30.0, 8.0);
  Fill(&g, 2.0, 2.5, 28.0, 5.5);
  return g;
}

// A 12 m room centred at (20, 20) with five corridors leaving it: one to
// the left, right and bottom, and two to the top.
OccupancyGrid RoomWithFiveExits() {
  OccupancyGrid g = Solid(40.0, 40.0);
  Fill(&g, 14.0, 14.0, 26.0, 26.0);
  Fill(&g, 2.0, 18.5, 14.0, 21.5);
  Fill(&g, 26.0, 18.5, 38.0, 21.5);
  Fill(&g, 18.5, 2.0, 21.5, 14.0);
  Fill(&g, 15.0, 26.0, 18.0, 38.0);
  Fill(&g, 22.0, 26.0, 25.0, 38.0);
  return g;
}

TEST(TurningPointsTest, TypeNamesAndWeights) {
  EXPECT_STREQ(ToString(TurnType::kQuarter), "quarter");
  EXPECT_STREQ(ToString(TurnType::kT), "T");
  EXPECT_STREQ(ToString(TurnType::kCross), "cross");
  EXPECT_STREQ(ToString(TurnType::kOther), "other");
  const double p[4] = {0.1, 0.2, 0.3, 0.4};
  EXPECT_EQ(ContextWeight(TurnType::kQuarter, p), 0.1);
  EXPECT_EQ(ContextWeight(TurnType::kT, p), 0.2);
  EXPECT_EQ(ContextWeight(TurnType::kCross, p), 0.3);
  EXPECT_EQ(ContextWeight(TurnType::kOther, p), 0.4);
}

TEST(TurningPointsTest, StraightCorridorHasNone) {
  const std::vector<TurningPoint> turns = Turns(Straight());
  EXPECT_TRUE(turns.empty()) << Describe(turns);
}

TEST(TurningPointsTest, LCornerIsOneQuarterTurn) {
  ExpectOneTurn(Turns(LCorridor()), TurnType::kQuarter, 1, {18.5, 3.5});
}

TEST(TurningPointsTest, TJunctionIsOneT) {
  ExpectOneTurn(Turns(TJunction()), TurnType::kT, 2, {15.0, 3.5});
}

TEST(TurningPointsTest, CrossingIsOneCross) {
  ExpectOneTurn(Turns(Crossing()), TurnType::kCross, 3, {15.0, 15.0});
}

TEST(TurningPointsTest, RoomWithFiveExitsIsOneOther) {
  ExpectOneTurn(Turns(RoomWithFiveExits()), TurnType::kOther, 4, {20.0, 20.0});
}

TEST(TurningPointsTest, ZCorridorHasTwoQuarterTurns) {
  OccupancyGrid g = Solid(30.0, 24.0);
  Fill(&g, 2.0, 2.0, 15.0, 5.0);    // along x, to (13.5, 3.5)
  Fill(&g, 12.0, 2.0, 15.0, 20.0);  // up, to (13.5, 18.5)
  Fill(&g, 12.0, 17.0, 28.0, 20.0);
  const std::vector<TurningPoint> turns = Turns(g);
  ASSERT_EQ(turns.size(), 2u) << Describe(turns);
  for (const TurningPoint& t : turns) EXPECT_EQ(t.type, TurnType::kQuarter) << Describe(turns);
  // Sorted by position: the lower corner first.
  EXPECT_LT((turns[0].position - Eigen::Vector2d(13.5, 3.5)).norm(), 2.0) << Describe(turns);
  EXPECT_LT((turns[1].position - Eigen::Vector2d(13.5, 18.5)).norm(), 2.0) << Describe(turns);
}

// Two crossings one maze pitch (3.3 m) apart, as GenerateMaze makes them: a
// vertical corridor crossed by two horizontal ones behind a 0.3 m wall.
// They are further apart than the corridor is wide, so they are two
// crosses, not merged into one.
TEST(TurningPointsTest, TwoCrossingsAPitchApartAreTwoCrosses) {
  OccupancyGrid g = Solid(30.0, 30.0);
  Fill(&g, 13.5, 2.0, 16.5, 28.0);
  Fill(&g, 2.0, 11.85, 28.0, 14.85);
  Fill(&g, 2.0, 15.15, 28.0, 18.15);
  const std::vector<TurningPoint> turns = Turns(g);
  ASSERT_EQ(turns.size(), 2u) << Describe(turns);
  for (const TurningPoint& t : turns) EXPECT_EQ(t.type, TurnType::kCross) << Describe(turns);
  EXPECT_LT((turns[0].position - Eigen::Vector2d(15.0, 13.35)).norm(), 1.0) << Describe(turns);
  EXPECT_LT((turns[1].position - Eigen::Vector2d(15.0, 16.65)).norm(), 1.0) << Describe(turns);
}

TEST(TurningPointsTest, GentleBendIsNoTurn) {
  // Two straight 3 m corridors meeting at 30 degrees, below min_bend_deg.
  OccupancyGrid g = Solid(40.0, 16.0);
  const Eigen::Vector2d a(3.0, 4.0), b(20.0, 4.0);
  const Eigen::Vector2d c = b + 17.0 * Eigen::Vector2d(std::cos(M_PI / 6), std::sin(M_PI / 6));
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Eigen::Vector2d p = g.CellCenter(x, y);
      auto dist = [&](const Eigen::Vector2d& s, const Eigen::Vector2d& e) {
        const double t = std::clamp((p - s).dot(e - s) / (e - s).squaredNorm(), 0.0, 1.0);
        return (p - (s + t * (e - s))).norm();
      };
      if (std::min(dist(a, b), dist(b, c)) < 1.5) g.at(x, y) = 0;
    }
  }
  const std::vector<TurningPoint> turns = Turns(g);
  EXPECT_TRUE(turns.empty()) << Describe(turns);
}

TEST(TurningPointsTest, IsDeterministic) {
  for (const OccupancyGrid& g : {Crossing(), RoomWithFiveExits()}) {
    const std::vector<TurningPoint> a = Turns(g), b = Turns(g);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].position, b[i].position);
      EXPECT_EQ(a[i].type, b[i].type);
      EXPECT_EQ(a[i].ways_on, b[i].ways_on);
    }
  }
}

// The offline map finds the same turning points as the detector on its own,
// and ContextSum counts the ones within the radius with their weights.
TEST(TurningPointsTest, OfflineMapCarriesThemAndSumsTheirContext) {
  const OccupancyGrid g = TJunction();
  const OfflineMap map(g, OfflineMapParams{});
  const std::vector<TurningPoint> turns = Turns(g);
  ASSERT_EQ(map.turns().size(), turns.size());
  for (size_t i = 0; i < turns.size(); ++i) {
    EXPECT_EQ(map.turns()[i].position, turns[i].position);
    EXPECT_EQ(map.turns()[i].type, turns[i].type);
  }
  ASSERT_EQ(turns.size(), 1u) << Describe(turns);
  const double w[4] = {1.0, 10.0, 100.0, 1000.0};
  const Eigen::Vector2d t = turns[0].position;
  EXPECT_EQ(map.ContextSum(t, 0.5, w), 10.0);
  EXPECT_EQ(map.ContextSum(t + Eigen::Vector2d(2.9, 0.0), 3.0, w), 10.0);
  EXPECT_EQ(map.ContextSum(t + Eigen::Vector2d(3.1, 0.0), 3.0, w), 0.0);
  EXPECT_EQ(map.ContextSum({25.0, 15.0}, 5.0, w), 0.0);
}

}  // namespace
}  // namespace evacsim::guidance
