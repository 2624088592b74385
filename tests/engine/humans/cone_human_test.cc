#include "engine/humans/cone_human.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/world/ellipse_world.h"

namespace evacsim::engine {
namespace {

// Open ground: one free-space ellipse far larger than the cone's range.
const EllipseWorld kOpen({guidance::EllipseFromAxes({0, 0}, 100.0, 100.0, 0.0)});

Eigen::Vector2d AtBearing(double deg, double dist) {
  const double a = DegToRad(deg);
  return Eigen::Vector2d(dist * std::cos(a), dist * std::sin(a));
}

TEST(ConeHuman, SeesOnlyInsideTheFieldOfView) {
  const ConeHuman human(ConeHumanParams{}, Pose2{}, kOpen);  // 90 deg, facing +x
  EXPECT_TRUE(human.Sees(AtBearing(0, 3)));
  EXPECT_TRUE(human.Sees(AtBearing(44, 3)));
  EXPECT_TRUE(human.Sees(AtBearing(-44, 3)));
  EXPECT_FALSE(human.Sees(AtBearing(46, 3)));
  EXPECT_FALSE(human.Sees(AtBearing(-46, 3)));
  EXPECT_FALSE(human.Sees(AtBearing(180, 3)));
}

TEST(ConeHuman, FieldOfViewFollowsTheYaw) {
  Pose2 pose;
  pose.yaw = M_PI;  // facing -x
  const ConeHuman human(ConeHumanParams{}, pose, kOpen);
  EXPECT_TRUE(human.Sees(AtBearing(170, 3)));
  EXPECT_TRUE(human.Sees(AtBearing(-170, 3)));  // across the +-pi seam
  EXPECT_FALSE(human.Sees(AtBearing(0, 3)));
}

TEST(ConeHuman, SeesOnlyWithinRange) {
  ConeHumanParams params;
  params.range_m = 7.5;
  const ConeHuman human(params, Pose2{}, kOpen);
  EXPECT_TRUE(human.Sees(AtBearing(10, 7.4)));
  EXPECT_FALSE(human.Sees(AtBearing(10, 7.6)));
}

TEST(ConeHuman, WallsOfTheWorldOcclude) {
  // An L-shaped corridor: east along y = 0, then north along x = 9.
  const EllipseWorld world({guidance::EllipseFromAxes({0, 0}, 10.0, 1.0, 0.0),
                            guidance::EllipseFromAxes({9, 5}, 1.0, 6.0, 0.0)});
  Pose2 pose;
  pose.position = {4.0, 0.0};
  const ConeHuman in_the_open(ConeHumanParams{}, pose, kOpen);
  const ConeHuman in_the_corridor(ConeHumanParams{}, pose, world);
  const Eigen::Vector2d round_the_corner(9.0, 3.0);  // 5.8 m away at 31 deg: in the cone
  EXPECT_TRUE(in_the_open.Sees(round_the_corner));
  EXPECT_FALSE(in_the_corridor.Sees(round_the_corner));
  EXPECT_TRUE(in_the_corridor.Sees(Eigen::Vector2d(8.5, 0.0)));  // down the corridor
}

TEST(ConeHuman, WalksTowardTheAgentItSeesAndStopsNearIt) {
  ConeHumanParams params;
  params.speed_mps = 1.0;
  params.stop_distance_m = 1.0;
  ConeHuman human(params, Pose2{}, kOpen);
  const Pose2 agent{Eigen::Vector2d(3.0, 0.0), 0.0};
  human.Step(agent, 0.1);
  EXPECT_TRUE(human.saw_agent());
  EXPECT_NEAR(human.pose().position.x(), 0.1, 1e-12);
  for (int i = 0; i < 100; ++i) human.Step(agent, 0.1);
  EXPECT_NEAR(human.pose().position.x(), 2.0, 1e-9);  // stop_distance short of it
}

TEST(ConeHuman, ScansInPlaceWhenTheAgentIsOutOfView) {
  ConeHuman human(ConeHumanParams{}, Pose2{}, kOpen);
  human.Step(Pose2{AtBearing(180, 3), 0.0}, 0.1);
  EXPECT_FALSE(human.saw_agent());
  EXPECT_EQ(human.pose().position, Eigen::Vector2d::Zero());
  EXPECT_NEAR(std::abs(human.pose().yaw), ConeHumanParams{}.scan_rate_rps * 0.1, 1e-12);
}

}  // namespace
}  // namespace evacsim::engine
