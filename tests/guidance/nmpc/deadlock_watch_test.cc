// DeadlockWatch: when a guide and a person count as deadlocked, and when the
// break is over.
#include "guidance/nmpc/deadlock_watch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace evacsim::guidance {
namespace {

constexpr double kDt = 0.1;

// Steps the watch `seconds` with both standing where they are; returns the
// time at which it began to break, or NaN.
double StandTogether(DeadlockWatch& watch, const Eigen::Vector2d& person,
                     const Eigen::Vector2d& guide, double seconds, double t0 = 0.0) {
  const int steps = static_cast<int>(std::lround(seconds / kDt));
  for (int i = 1; i <= steps; ++i) {
    if (watch.Update(kDt, person, guide)) return t0 + i * kDt;
  }
  return std::nan("");
}

TEST(DeadlockWatch, APairStandingStillTogetherIsABreakAfterTheStillTime) {
  DeadlockWatch watch;
  const double began = StandTogether(watch, {0.0, 0.0}, {1.0, 0.0}, 10.0);
  // The first Update anchors and counts its period: three seconds in all.
  EXPECT_NEAR(began, 3.0, 1e-9);
  EXPECT_TRUE(watch.breaking());
  EXPECT_EQ(watch.breaks(), 1);
}

TEST(DeadlockWatch, AGuideFarFromThePersonOrMovingIsNoDeadlock) {
  DeadlockWatch far;
  EXPECT_TRUE(std::isnan(StandTogether(far, {0.0, 0.0}, {1.7, 0.0}, 10.0)));
  // The guide circles the person at 1 m: it never stands still.
  DeadlockWatch circling;
  for (int i = 0; i < 100; ++i) {
    const double a = 0.4 * i;
    EXPECT_FALSE(circling.Update(kDt, {0.0, 0.0}, {std::cos(a), std::sin(a)})) << i;
  }
  EXPECT_EQ(circling.breaks(), 0);
}

TEST(DeadlockWatch, APersonWhoWalksIsNoDeadlock) {
  DeadlockWatch watch;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector2d person(0.1 * i, 0.0);  // 1 m/s
    EXPECT_FALSE(watch.Update(kDt, person, person + Eigen::Vector2d(1.0, 0.0))) << i;
  }
}

TEST(DeadlockWatch, TheBreakEndsOnceThePersonWalksAndAnotherNeedsAFreshWait) {
  DeadlockWatch watch;
  ASSERT_FALSE(std::isnan(StandTogether(watch, {0.0, 0.0}, {1.0, 0.0}, 5.0)));
  // The guide moves off while the person still stands: still breaking.
  EXPECT_TRUE(watch.Update(kDt, {0.0, 0.0}, {2.0, 1.0}));
  // The person has walked 0.6 m: the break is over.
  EXPECT_FALSE(watch.Update(kDt, {0.6, 0.0}, {2.0, 1.0}));
  // Standing again, it takes the full still time before the next break.
  EXPECT_TRUE(std::isnan(StandTogether(watch, {0.6, 0.0}, {1.6, 0.0}, 2.9)));
  EXPECT_FALSE(std::isnan(StandTogether(watch, {0.6, 0.0}, {1.6, 0.0}, 0.3)));
  EXPECT_EQ(watch.breaks(), 2);
}

TEST(DeadlockWatch, ABreakThatDoesNotFreeThePersonEndsAfterMaxBreak) {
  DeadlockParams p;
  p.max_break_s = 5.0;
  DeadlockWatch watch(p);
  ASSERT_FALSE(std::isnan(StandTogether(watch, {0.0, 0.0}, {1.0, 0.0}, 5.0)));
  int breaking = 0;
  for (int i = 0; i < 100 && watch.Update(kDt, {0.0, 0.0}, {1.0, 0.0}); ++i) ++breaking;
  EXPECT_NEAR((breaking + 1) * kDt, 5.0, 0.15);  // 5 s in all, its first step included
  // And then, still standing, a fresh wait and a second break.
  EXPECT_FALSE(std::isnan(StandTogether(watch, {0.0, 0.0}, {1.0, 0.0}, 3.1)));
  EXPECT_EQ(watch.breaks(), 2);
}

TEST(DeadlockWatch, NonFinitePositionsAreIgnoredAndResetForgetsAll) {
  DeadlockWatch watch;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(watch.Update(kDt, {nan, 0.0}, {1.0, 0.0}));
  ASSERT_FALSE(std::isnan(StandTogether(watch, {0.0, 0.0}, {1.0, 0.0}, 5.0)));
  watch.Reset();
  EXPECT_FALSE(watch.breaking());
  EXPECT_EQ(watch.breaks(), 0);
}

TEST(DeadlockWatch, BadParametersAreRejectedNamingThem) {
  const auto message = [](DeadlockParams p) {
    try {
      DeadlockWatch watch(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  DeadlockParams p;
  p.still_time_s = 0.0;
  EXPECT_NE(message(p).find("still_time"), std::string::npos) << message(p);
  p = {};
  p.near_m = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(p).find("near"), std::string::npos) << message(p);
  p = {};
  p.release_m = -1.0;
  EXPECT_NE(message(p).find("release"), std::string::npos) << message(p);
}

}  // namespace
}  // namespace evacsim::guidance
