#include "engine/humans/key_human.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "engine/humans/cone_sight.h"
#include "engine/world/ellipse_world.h"

namespace evacsim::engine {
namespace {

constexpr double kForever = std::numeric_limits<double>::infinity();
constexpr double kDt = 0.1;

// Open ground: one free-space ellipse far larger than any walk here.
const EllipseWorld kOpen({guidance::EllipseFromAxes({0, 0}, 100.0, 100.0, 0.0)});
const Pose2 kUav{Eigen::Vector2d(50.0, 0.0), 0.0};

KeyScript Holding(Key key, double from_s, double until_s) {
  KeyScript script;
  Hold(&script, key, from_s, until_s);
  return script;
}

void Steps(KeyHuman* human, int steps) {
  for (int i = 0; i < steps; ++i) human->Step(kUav, kDt);
}

TEST(KeyHuman, ForwardWalksAtTheSpeed) {
  KeyHuman human(KeyHumanParams{}, Holding(Key::kForward, 0.0, 2.0), Pose2{}, kOpen);
  Steps(&human, 30);
  EXPECT_NEAR(human.pose().position.x(), 2.0, 1e-12);
  EXPECT_EQ(human.pose().position.y(), 0.0);
  EXPECT_EQ(human.pose().yaw, 0.0);
}

TEST(KeyHuman, BackWalksBackwardAndCancelsForward) {
  KeyScript script = Holding(Key::kBack, 0.0, 1.0);
  Hold(&script, Key::kForward, 0.5, 1.0);
  KeyHumanParams params;
  params.speed_mps = 2.0;
  KeyHuman human(params, script, Pose2{}, kOpen);
  Steps(&human, 20);
  EXPECT_NEAR(human.pose().position.x(), -1.0, 1e-12);  // 0.5 s back at 2 m/s
}

TEST(KeyHuman, TurnLeftForAQuarterTurnsNinetyDegreesThenWalksThatWay) {
  const KeyHumanParams params;
  const double quarter_s = (M_PI / 2.0) / params.turn_rate_rps;  // not a whole number of steps
  KeyScript script = Holding(Key::kTurnLeft, 0.0, quarter_s);
  Hold(&script, Key::kForward, 2.0, 3.0);
  KeyHuman human(params, script, Pose2{}, kOpen);
  Steps(&human, 20);
  EXPECT_NEAR(human.pose().yaw, M_PI / 2.0, 1e-12);
  EXPECT_EQ(human.pose().position, Eigen::Vector2d::Zero());
  Steps(&human, 10);
  EXPECT_NEAR(human.pose().position.x(), 0.0, 1e-12);
  EXPECT_NEAR(human.pose().position.y(), 1.0, 1e-12);
}

TEST(KeyHuman, TurnRightTurnsClockwiseAndTheYawWraps) {
  Pose2 start;
  start.yaw = -3.0;
  KeyHuman human(KeyHumanParams{}, Holding(Key::kTurnRight, 0.0, 0.5), start, kOpen);
  Steps(&human, 10);
  EXPECT_NEAR(human.pose().yaw, WrapAngle(-3.0 - 0.6), 1e-12);
  EXPECT_GT(human.pose().yaw, 0.0);  // -3.6 rad is 2.68 rad
}

TEST(KeyHuman, StrafesSidewaysOfTheHeading) {
  Pose2 start;
  start.yaw = M_PI / 2.0;  // facing +y: left is -x
  KeyScript script = Holding(Key::kStrafeLeft, 0.0, 1.0);
  Hold(&script, Key::kStrafeRight, 1.0, 1.5);
  KeyHuman human(KeyHumanParams{}, script, start, kOpen);
  Steps(&human, 10);
  EXPECT_NEAR(human.pose().position.x(), -1.0, 1e-12);
  EXPECT_NEAR(human.pose().position.y(), 0.0, 1e-12);
  Steps(&human, 10);
  EXPECT_NEAR(human.pose().position.x(), -0.5, 1e-12);
  EXPECT_EQ(human.pose().yaw, M_PI / 2.0);
}

TEST(KeyHuman, AWallStopsTheWalk) {
  const EllipseWorld room({guidance::EllipseFromAxes({0, 0}, 1.05, 1.05, 0.0)});
  KeyHuman human(KeyHumanParams{}, Holding(Key::kForward, 0.0, kForever), Pose2{}, room);
  Steps(&human, 50);
  EXPECT_NEAR(human.pose().position.x(), 1.0, 1e-9);  // the step to 1.1 is not taken
  EXPECT_TRUE(room.IsFree(human.pose().position));
}

TEST(KeyHuman, AHoldWithinAStepCountsOnlyItsPart) {
  KeyScript script = Holding(Key::kForward, 0.05, kForever);
  Hold(&script, Key::kStrafeLeft, 0.02, 0.07);
  KeyHuman human(KeyHumanParams{}, script, Pose2{}, kOpen);
  human.Step(kUav, kDt);
  EXPECT_NEAR(human.pose().position.x(), 0.05, 1e-15);
  EXPECT_NEAR(human.pose().position.y(), 0.05, 1e-15);
  human.Step(kUav, kDt);
  EXPECT_NEAR(human.pose().position.x(), 0.15, 1e-15);
  EXPECT_NEAR(human.pose().position.y(), 0.05, 1e-15);
}

TEST(KeyHuman, AHoldAddedBeforeTheStepItStartsInCounts) {
  KeyHuman human(KeyHumanParams{}, KeyScript{}, Pose2{}, kOpen);
  human.Step(kUav, kDt);
  Hold(&human.script(), Key::kForward, KeyTime(0.1), KeyTime(0.25));  // as a recorder would
  human.Step(kUav, kDt);
  EXPECT_NEAR(human.pose().position.x(), 0.1, 1e-15);
  Steps(&human, 5);
  EXPECT_NEAR(human.pose().position.x(), 0.15, 1e-15);
}

// A busy script with every key, times to the millisecond.
KeyScript BusyScript() {
  KeyScript script;
  for (int i = 0; i < 60; ++i) {
    const double from = KeyTime(0.37 * i + 0.011 * (i % 3));
    Hold(&script, kAllKeys[(i * 5) % kKeyCount], from, KeyTime(from + 0.2 + 0.031 * (i % 7)));
  }
  return script;
}

std::vector<Pose2> Trajectory(const KeyScript& script) {
  const EllipseWorld world({guidance::EllipseFromAxes({0, 0}, 3.0, 2.0, 0.3)});
  KeyHuman human(KeyHumanParams{}, script, Pose2{}, world);
  std::vector<Pose2> poses;
  for (int i = 0; i < 250; ++i) {
    human.Step(kUav, kDt);
    poses.push_back(human.pose());
  }
  return poses;
}

void ExpectBitIdentical(const std::vector<Pose2>& a, const std::vector<Pose2>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].position.x(), b[i].position.x()) << "step " << i;
    ASSERT_EQ(a[i].position.y(), b[i].position.y()) << "step " << i;
    ASSERT_EQ(a[i].yaw, b[i].yaw) << "step " << i;
  }
}

TEST(KeyHuman, TheSameScriptReplaysTheSameTrajectory) {
  const std::vector<Pose2> first = Trajectory(BusyScript());
  ExpectBitIdentical(first, Trajectory(BusyScript()));
  double farthest = 0.0;  // it went somewhere
  for (const Pose2& pose : first) farthest = std::max(farthest, pose.position.norm());
  EXPECT_GT(farthest, 0.5);
}

TEST(KeyHuman, AFormattedAndParsedScriptReplaysTheSameTrajectory) {
  const KeyScript script = BusyScript();
  const KeyScript parsed = ParseKeyScript(FormatKeyScript(script), "keys.txt");
  ExpectBitIdentical(Trajectory(script), Trajectory(parsed));
}

TEST(KeyHuman, SeesTheUavThroughItsSight) {
  ConeSight sight(90.0, 7.5, kOpen);
  const double half_turn_s = M_PI / KeyHumanParams{}.turn_rate_rps;
  KeyHuman human(KeyHumanParams{}, Holding(Key::kTurnLeft, 1.0, 1.0 + half_turn_s), Pose2{}, kOpen,
                 &sight);
  const Pose2 ahead{Eigen::Vector2d(3.0, 0.0), 0.0};
  human.Step(ahead, kDt);
  EXPECT_TRUE(human.saw_agent());
  human.Step(Pose2{Eigen::Vector2d(9.0, 0.0), 0.0}, kDt);  // out of range
  EXPECT_FALSE(human.saw_agent());
  for (int i = 0; i < 40; ++i) human.Step(ahead, kDt);  // now facing away
  EXPECT_NEAR(std::abs(human.pose().yaw), M_PI, 1e-9);
  EXPECT_FALSE(human.saw_agent());
  human.Step(Pose2{Eigen::Vector2d(-3.0, 0.0), 0.0}, kDt);
  EXPECT_TRUE(human.saw_agent());
}

TEST(KeyHuman, WithoutASightTheUavIsNeverSeen) {
  KeyHuman human(KeyHumanParams{}, KeyScript{}, Pose2{}, kOpen);
  human.Step(Pose2{Eigen::Vector2d(3.0, 0.0), 0.0}, kDt);
  EXPECT_FALSE(human.saw_agent());
}

TEST(KeyHuman, RefusesBadParameters) {
  KeyHumanParams slow;
  slow.speed_mps = -1.0;
  EXPECT_THROW(KeyHuman(slow, KeyScript{}, Pose2{}, kOpen), std::invalid_argument);
  KeyHumanParams spinning;
  spinning.turn_rate_rps = std::nan("");
  EXPECT_THROW(KeyHuman(spinning, KeyScript{}, Pose2{}, kOpen), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
