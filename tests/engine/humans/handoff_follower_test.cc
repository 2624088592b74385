#include "engine/humans/handoff_follower.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "engine/world/ellipse_world.h"

namespace evacsim::engine {
namespace {

// A hall 24 m long and 6 m wide around the x axis from -2 to 22 m.
const EllipseWorld kHall({guidance::EllipseFromAxes({10, 0}, 12.0, 3.0, 0.0)});

TEST(HandoffFollower, WalksTheCheckpointsAtItsSpeedWithoutNoise) {
  HandoffFollowerParams params;
  params.noise_sigma_m = 0.0;
  const std::vector<Eigen::Vector2d> path = {{0, 0}, {6, 0}, {12, 1}};
  HandoffFollower human(params, path, kHall);
  EXPECT_FALSE(human.saw_agent());  // it watches no guide
  int steps = 0;
  while ((human.pose().position - path.back()).norm() > 1e-9 && steps < 1000) {
    human.Step(Pose2{}, 0.1);
    ++steps;
  }
  // 12.08 m of path at 1 m/s in 0.1 s steps, less what passing each checkpoint
  // 0.5 m early cuts off the bend; it faces where it walks.
  EXPECT_GE(steps, 119);
  EXPECT_LE(steps, 121);
  EXPECT_NEAR(human.pose().yaw, std::atan2(1.0, 6.0), 1e-3);
  EXPECT_EQ(human.checkpoint(), 12);  // checkpoints every metre, then the exit
}

TEST(HandoffFollower, NoiseComesFromTheSeedAlone) {
  const std::vector<Eigen::Vector2d> path = {{0, 0}, {15, 0}};
  const auto walk = [&](std::uint64_t seed) {
    HandoffFollowerParams params;
    params.seed = seed;
    HandoffFollower human(params, path, kHall);
    for (int i = 0; i < 50; ++i)
      human.Step(Pose2{Eigen::Vector2d(100, 100), 0.0}, 0.1);  // UAV ignored
    return human.pose().position;
  };
  EXPECT_EQ(walk(7), walk(7));
  EXPECT_NE(walk(7), walk(8));
  EXPECT_GT((walk(7) - Eigen::Vector2d(5, 0)).norm(), 1e-3);  // noisy, near 5 m on
  EXPECT_LT((walk(7) - Eigen::Vector2d(5, 0)).norm(), 2.0);
}

TEST(HandoffFollower, NeverStepsOutOfTheFreeSpace) {
  HandoffFollowerParams params;
  params.noise_sigma_m = 1.0;  // large enough to throw it at the walls
  HandoffFollower human(params, {{0, 0}, {20, 0}}, kHall);
  for (int i = 0; i < 300; ++i) {
    human.Step(Pose2{}, 0.1);
    ASSERT_TRUE(kHall.IsFree(human.pose().position)) << "step " << i;
  }
}

TEST(HandoffFollower, RefusesABadPathOrParameter) {
  EXPECT_THROW(HandoffFollower(HandoffFollowerParams{}, {{0, 0}}, kHall), std::invalid_argument);
  EXPECT_THROW(HandoffFollower(HandoffFollowerParams{}, {{0, 0}, {NAN, 0}}, kHall),
               std::invalid_argument);
  HandoffFollowerParams params;
  params.speed_mps = 0.0;
  EXPECT_THROW(HandoffFollower(params, {{0, 0}, {5, 0}}, kHall), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
