#include "guidance/mapping/ellipse_route.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace evacsim::guidance {
namespace {

TEST(EllipseRoute, OneEllipseHoldingStartAndGoalIsTheWholeRoute) {
  const std::vector<Ellipse> world = {EllipseFromAxes({0, 0}, 10, 5, 0)};
  Route route;
  ASSERT_TRUE(BuildEllipseRoute(world, {-7, 0}, {8, 1}, &route));
  ASSERT_EQ(route.ellipses.size(), 1u);
  EXPECT_EQ(route.waypoints[0], Eigen::Vector2d(8, 1));
}

TEST(EllipseRoute, ChainsOverlappingEllipsesAndSkipsDetours) {
  // A row of three, listed out of order, plus a side room off the first.
  const std::vector<Ellipse> world = {
      EllipseFromAxes({16, 0}, 6, 2, 0),  // 0: the last of the row, holds the goal
      EllipseFromAxes({0, 5}, 2, 4, 0),   // 1: side room off ellipse 2
      EllipseFromAxes({0, 0}, 6, 2, 0),   // 2: holds the start
      EllipseFromAxes({8, 0}, 6, 2, 0),   // 3: the middle
  };
  Route route;
  const Eigen::Vector2d start(-4, 0), goal(19, 0);
  ASSERT_TRUE(BuildEllipseRoute(world, start, goal, &route));
  ASSERT_EQ(route.ellipses.size(), 3u);
  EXPECT_EQ(route.ellipses[0].center, world[2].center);
  EXPECT_EQ(route.ellipses[1].center, world[3].center);
  EXPECT_EQ(route.ellipses[2].center, world[0].center);
  ASSERT_EQ(route.waypoints.size(), 3u);
  for (int i = 0; i < 2; ++i) {
    // Well inside both: at most 80% of the way to either boundary.
    EXPECT_LE(route.ellipses[i].Level(route.waypoints[i]), 0.64) << i;
    EXPECT_LE(route.ellipses[i + 1].Level(route.waypoints[i]), 0.64) << i;
  }
  // The deepest point of each pair: midway, for these symmetric pairs.
  EXPECT_LT((route.waypoints[0] - Eigen::Vector2d(4, 0)).norm(), 0.1);
  EXPECT_LT((route.waypoints[1] - Eigen::Vector2d(12, 0)).norm(), 0.1);
  EXPECT_EQ(route.waypoints[2], goal);
}

TEST(EllipseRoute, ThinOverlapStillGivesAWaypointInsideBoth) {
  // The two overlap only for x in [4, 6], where no point is 80% inside both.
  const auto a = EllipseFromAxes({0, 0}, 6, 2, 0);
  const auto b = EllipseFromAxes({10, 0}, 6, 2, 0);
  Route route;
  ASSERT_TRUE(BuildEllipseRoute({a, b}, {-3, 0}, {13, 0}, &route));
  const Eigen::Vector2d p = route.waypoints[0];
  EXPECT_LT(a.Level(p), 1.0);
  EXPECT_LT(b.Level(p), 1.0);
  EXPECT_LT((p - Eigen::Vector2d(5, 0)).norm(), 0.2);
}

TEST(EllipseRoute, TurnsACornerOfRotatedEllipses) {
  // An L: east along y = 0, then a corridor turned to 90 degrees going north.
  const std::vector<Ellipse> world = {EllipseFromAxes({0, 0}, 10, 1.2, 0),
                                      EllipseFromAxes({9, 8}, 9, 1.2, M_PI / 2)};
  Route route;
  ASSERT_TRUE(BuildEllipseRoute(world, {-8, 0}, {9, 15}, &route));
  ASSERT_EQ(route.ellipses.size(), 2u);
  EXPECT_TRUE(world[0].Contains(route.waypoints[0]));
  EXPECT_TRUE(world[1].Contains(route.waypoints[0]));
}

TEST(EllipseRoute, FailsWithoutAChainOrOutsideTheFreeSpace) {
  const std::vector<Ellipse> world = {EllipseFromAxes({0, 0}, 5, 2, 0),
                                      EllipseFromAxes({12, 0}, 5, 2, 0)};
  Route route;
  EXPECT_FALSE(BuildEllipseRoute(world, {0, 0}, {12, 0}, &route));  // a 2 m gap
  EXPECT_FALSE(BuildEllipseRoute(world, {0, 10}, {1, 0}, &route));  // start outside
  EXPECT_FALSE(BuildEllipseRoute(world, {0, 0}, {1, 10}, &route));  // goal outside
  EXPECT_TRUE(route.ellipses.empty());                              // left alone
}

TEST(EllipseRoute, CrossesEllipsesThatHoldNeitherCentre) {
  const auto horizontal = EllipseFromAxes({0, 0}, 5, 0.5, 0);
  const auto vertical = EllipseFromAxes({4, 3}, 0.5, 4, 0);  // crosses near (4, 0)
  ASSERT_FALSE(horizontal.Contains(vertical.center));
  ASSERT_FALSE(vertical.Contains(horizontal.center));
  Route route;
  ASSERT_TRUE(BuildEllipseRoute({horizontal, vertical}, {-4, 0}, {4, 6}, &route));
  EXPECT_TRUE(horizontal.Contains(route.waypoints[0]));
  EXPECT_TRUE(vertical.Contains(route.waypoints[0]));
  const auto apart = EllipseFromAxes({4, 6}, 0.5, 4, 0);  // starts at y = 2: a gap
  EXPECT_FALSE(BuildEllipseRoute({horizontal, apart}, {-4, 0}, {4, 8}, &route));
}

}  // namespace
}  // namespace evacsim::guidance
