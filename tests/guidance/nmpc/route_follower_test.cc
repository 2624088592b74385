// The route follower: legs, the ellipses handed to the NMPC and the
// look-ahead goal.
#include "guidance/nmpc/route_follower.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace evacsim::guidance {
namespace {

// Three ellipses along +x overlapping around x = 8 and x = 16.
Route ThreeLegs() {
  Route r;
  for (int i = 0; i < 3; ++i) {
    r.ellipses.push_back(EllipseFromAxes({4.0 + 8.0 * i, 0.0}, 5.5, 1.5));
    r.waypoints.emplace_back(i < 2 ? 8.0 + 8.0 * i : 22.0, 0.0);
  }
  return r;
}

// The person 1 m behind the agent, facing it along +x: the viewpoint (r = 2)
// is 1 m ahead of the agent.
void Follow(RouteFollower& f, const Eigen::Vector2d& agent, NmpcInput* in) {
  in->human = agent - Eigen::Vector2d(1.0, 0.0);
  in->human_yaw = 0.0;
  f.Update(agent, in);
}

TEST(RouteFollowerTest, HandsCurrentAndNextEllipsesAndANearGoal) {
  RouteFollower f(ThreeLegs(), 3.0, 2.0);
  EXPECT_EQ(f.legs(), 3);
  NmpcInput in;
  Follow(f, {1.0, 0.0}, &in);
  EXPECT_EQ(f.leg(), 0);
  EXPECT_EQ(in.current.center, Eigen::Vector2d(4.0, 0.0));
  EXPECT_EQ(in.next.center, Eigen::Vector2d(12.0, 0.0));
  // Waypoint 7 m away: the goal is held 3 m ahead toward it.
  EXPECT_NEAR((in.goal - Eigen::Vector2d(4.0, 0.0)).norm(), 0.0, 1e-12);

  Follow(f, {6.0, 0.0}, &in);  // in ellipse 0 only (ellipse 1 starts at 6.5)
  EXPECT_EQ(f.leg(), 0);
  // The waypoint (8, 0) is 2 m away: the goal goes on 1 m along the next leg.
  EXPECT_NEAR((in.goal - Eigen::Vector2d(9.0, 0.0)).norm(), 0.0, 1e-12);

  Follow(f, {7.0, 0.0}, &in);  // inside the next ellipse: the next leg
  EXPECT_EQ(f.leg(), 1);
  EXPECT_EQ(in.current.center, Eigen::Vector2d(12.0, 0.0));
  EXPECT_EQ(in.next.center, Eigen::Vector2d(20.0, 0.0));
  EXPECT_NEAR((in.goal - Eigen::Vector2d(10.0, 0.0)).norm(), 0.0, 1e-12);

  Follow(f, {7.0, 0.0}, &in);  // back in ellipse 0 too, but the viewpoint is ahead
  EXPECT_EQ(f.leg(), 1);

  Follow(f, {21.0, 0.0}, &in);  // the last leg: next is the current one, goal the exit
  EXPECT_EQ(f.leg(), 2);
  EXPECT_EQ(in.current.center, in.next.center);
  EXPECT_NEAR((in.goal - Eigen::Vector2d(22.0, 0.0)).norm(), 0.0, 1e-12);
}

TEST(RouteFollowerTest, SkipsLegsWhenSeveralEllipsesContainTheAgent) {
  Route r = ThreeLegs();
  r.ellipses[1] = EllipseFromAxes({12.0, 0.0}, 20.0, 1.5);  // covers all of ellipse 0's axis
  RouteFollower f(r, 3.0, 2.0);
  NmpcInput in;
  Follow(f, {15.0, 0.0}, &in);  // inside ellipses 1 and 2
  EXPECT_EQ(f.leg(), 2);
}

TEST(RouteFollowerTest, RetractsTowardTheRejoinPointWhileTheHumanIsLost) {
  RouteFollower f(ThreeLegs(), 3.0, 2.0);
  NmpcInput in;
  Follow(f, {7.0, 0.0}, &in);
  ASSERT_EQ(f.leg(), 1);
  in.human_lost = true;
  in.rejoin_point = {2.0, 0.0};  // in ellipse 0 only
  f.Update({10.0, 0.0}, &in);    // in ellipse 1 only: back toward waypoint 0
  EXPECT_EQ(f.leg(), 1);
  EXPECT_EQ(in.current.center, Eigen::Vector2d(12.0, 0.0));
  EXPECT_EQ(in.next.center, Eigen::Vector2d(4.0, 0.0));  // the previous ellipse
  EXPECT_NEAR((in.goal - Eigen::Vector2d(8.0, 0.0)).norm(), 0.0, 1e-12);
  f.Update({8.0, 0.0}, &in);  // inside the previous ellipse: the leg steps back
  EXPECT_EQ(f.leg(), 0);
  EXPECT_EQ(in.current.center, Eigen::Vector2d(4.0, 0.0));
  EXPECT_NEAR((in.goal - Eigen::Vector2d(5.0, 0.0)).norm(), 0.0, 1e-12);  // 3 m toward (2, 0)
  in.human_lost = false;  // sight regained: on along the route
  Follow(f, {8.0, 0.0}, &in);
  EXPECT_EQ(f.leg(), 1);
  EXPECT_EQ(in.next.center, Eigen::Vector2d(20.0, 0.0));
}

TEST(RouteFollowerTest, KeepsTheViewpointInTheEllipsesItOffers) {
  RouteFollower f(ThreeLegs(), 3.0, 2.0);
  NmpcInput in;
  // The agent is in ellipses 0 and 1, but the person lags: the viewpoint
  // (5, 0) is in ellipse 0 only, so the leg holds.
  in.human = {3.0, 0.0};
  in.human_yaw = 0.0;
  f.Update({7.0, 0.0}, &in);
  EXPECT_EQ(f.leg(), 0);
  EXPECT_EQ(in.current.center, Eigen::Vector2d(4.0, 0.0));
  in.human = {6.0, 0.0};  // viewpoint (8, 0), in both: on to leg 1
  f.Update({7.0, 0.0}, &in);
  EXPECT_EQ(f.leg(), 1);
  in.human = {3.0, 0.0};  // the person turns back: viewpoint (1, 0), in ellipse 0 only
  in.human_yaw = M_PI;
  f.Update({7.0, 0.0}, &in);
  EXPECT_EQ(f.leg(), 0);
  f.Update({10.0, 0.0}, &in);  // not inside ellipse 0 any more: no leg to step back to
  in.human = {9.0, 0.0};
  in.human_yaw = 0.0;
  f.Update({10.0, 0.0}, &in);
  EXPECT_EQ(f.leg(), 1);
  // A viewpoint clipped short by a wall (viewpoint_reach) is where it counts.
  in.human = {3.0, 0.0};
  in.viewpoint_reach = 0.5;  // viewpoint (3.5, 0), in ellipse 0 only
  f.Update({7.0, 0.0}, &in);
  EXPECT_EQ(f.leg(), 0);
}

TEST(RouteFollowerTest, TheGoalGoesPastANearWaypointOnlyAlongAWayInsideTheEllipses) {
  // An L: a 1 m band along x, then a 1 m band along y, overlapping at (8.5, 0).
  Route r;
  r.ellipses = {EllipseFromAxes({4.0, 0.0}, 5.5, 0.5), EllipseFromAxes({8.5, 5.0}, 0.5, 5.5)};
  r.waypoints = {{8.5, 0.0}, {8.5, 9.0}};
  RouteFollower f(r, 3.0, 2.0);
  NmpcInput in;
  // 2.5 m from the waypoint; 0.5 m on up the second leg is (8.5, 0.5), but
  // the straight way there cuts the corner outside both bands: the goal
  // goes only as far up as that way stays inside, within the overlap.
  Follow(f, {6.0, 0.0}, &in);
  ASSERT_EQ(f.leg(), 0);
  EXPECT_NEAR(in.goal.x(), 8.5, 1e-12);
  EXPECT_GT(in.goal.y(), 0.0);
  EXPECT_LT(in.goal.y(), 0.5 - 1e-9);  // not the full 0.5 m
  // The follower tests the way every 0.1 m; between its samples it may
  // graze the boundary by a little.
  for (int i = 1; i <= 100; ++i) {
    const Eigen::Vector2d p =
        Eigen::Vector2d(6.0, 0.0) + (in.goal - Eigen::Vector2d(6.0, 0.0)) * (i / 100.0);
    EXPECT_TRUE(r.ellipses[0].Contains(p, 0.02) || r.ellipses[1].Contains(p, 0.02))
        << p.transpose();
  }
  // From inside the overlap the way up is clear: the goal moves on.
  Follow(f, {8.5, -0.3}, &in);
  EXPECT_EQ(f.leg(), 1);
  EXPECT_NEAR((in.goal - Eigen::Vector2d(8.5, 2.7)).norm(), 0.0, 1e-9);
}

TEST(RouteFollowerTest, NeverHoldsALegTheAgentHasLeft) {
  // The NMPC keeps the start of the horizon in the current ellipse, so an
  // agent outside it has no feasible plan: the leg moves on even for a
  // viewpoint behind, and a retreat steps back once the agent has left.
  RouteFollower f(ThreeLegs(), 3.0, 2.0);
  NmpcInput in;
  in.human = {3.0, 0.0};  // viewpoint (5, 0): in ellipse 0 only
  in.human_yaw = 0.0;
  f.Update({7.0, 0.0}, &in);
  EXPECT_EQ(f.leg(), 0);       // held: the agent is still inside ellipse 0
  f.Update({10.0, 0.0}, &in);  // ellipse 0 ends at 9.5
  EXPECT_EQ(f.leg(), 1);
  EXPECT_TRUE(in.current.Contains({10.0, 0.0}));
  in.human_lost = true;
  in.rejoin_point = {12.0, 0.0};  // in ellipse 1: no retreat needed by itself
  f.Update({15.0, 0.0}, &in);     // inside ellipse 2 too, but a lost agent does not move on
  EXPECT_EQ(f.leg(), 1);
  f.Update({7.0, 0.0}, &in);  // in ellipses 0 and 1, the rejoin point in 1: stays
  EXPECT_EQ(f.leg(), 1);
  RouteFollower g(ThreeLegs(), 3.0, 2.0);
  in.human_lost = false;
  in.human = {12.0, 0.0};
  g.Update({13.0, 0.0}, &in);
  ASSERT_EQ(g.leg(), 1);
  in.human_lost = true;
  in.rejoin_point = {12.0, 0.0};
  g.Update({5.0, 0.0}, &in);  // drifted out of ellipse 1 into ellipse 0
  EXPECT_EQ(g.leg(), 0);
  EXPECT_TRUE(in.current.Contains({5.0, 0.0}));
}

TEST(RouteFollowerTest, RejectsBadRoutes) {
  EXPECT_THROW(RouteFollower(Route{}, 3.0, 2.0), std::invalid_argument);
  Route r = ThreeLegs();
  r.waypoints.pop_back();
  EXPECT_THROW(RouteFollower(r, 3.0, 2.0), std::invalid_argument);
  EXPECT_THROW(RouteFollower(ThreeLegs(), 0.0, 2.0), std::invalid_argument);
  EXPECT_THROW(RouteFollower(ThreeLegs(), std::numeric_limits<double>::quiet_NaN(), 2.0),
               std::invalid_argument);
  r = ThreeLegs();
  r.ellipses[1].shape(0, 0) = -1.0;
  try {
    RouteFollower f(r, 3.0, 2.0);
    ADD_FAILURE() << "a bad ellipse was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("route ellipse 1"), std::string::npos) << e.what();
  }
  r = ThreeLegs();
  r.waypoints[2].x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(RouteFollower(r, 3.0, 2.0), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::guidance
