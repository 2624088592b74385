// The LPS-like pose source: when it samples, what it holds, and the
// statistics of its error.
#include "engine/sim/pose_tracking.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace evacsim::engine {
namespace {

// The truth at step i: both walk east at 1 m/s, apart, the person turning.
Pose2 HumanAt(int i) {
  return Pose2{Eigen::Vector2d(0.1 * i, 1.0), 0.01 * i};
}
Eigen::Vector2d UavAt(int i) {
  return Eigen::Vector2d(2.0 + 0.1 * i, 1.5);
}

// What the source gives at steps 0..n-1 of dt.
std::vector<TrackedPoses> Track(const PoseTrackingParams& params, std::uint64_t seed, int n,
                                double dt = 0.1) {
  PoseTracker tracker(params, seed);
  std::vector<TrackedPoses> out;
  for (int i = 0; i < n; ++i) out.push_back(tracker.Observe(i * dt, HumanAt(i), UavAt(i)));
  return out;
}

bool Same(const TrackedPoses& a, const TrackedPoses& b) {
  return a.human.position == b.human.position && a.human.yaw == b.human.yaw && a.uav == b.uav;
}

TEST(PoseTracker, AtFiveHzWithStepsOfATenthEachSampleIsHeldForTwoSteps) {
  PoseTrackingParams params;
  params.rate_hz = 5.0;
  PoseTracker tracker(params, 7);
  TrackedPoses held;
  for (int i = 0; i < 100; ++i) {
    const TrackedPoses now = tracker.Observe(i * 0.1, HumanAt(i), UavAt(i));
    EXPECT_EQ(tracker.samples(), i / 2 + 1) << "step " << i;
    if (i % 2 == 1) {
      EXPECT_TRUE(Same(now, held)) << "step " << i << " holds the sample of step " << i - 1;
    } else {
      // A fresh sample: near this step's truth, the yaw exactly this step's.
      EXPECT_LE((now.uav - UavAt(i)).lpNorm<Eigen::Infinity>(), params.noise_m) << i;
      EXPECT_EQ(now.human.yaw, HumanAt(i).yaw) << i;
    }
    held = now;
  }
}

TEST(PoseTracker, AtTheControlRateOrFasterEveryStepIsAFreshSample) {
  for (const double rate : {10.0, 25.0, 100.0}) {
    PoseTrackingParams params;
    params.rate_hz = rate;
    PoseTracker tracker(params, 3);
    for (int i = 0; i < 1000; ++i) tracker.Observe(i * 0.1, HumanAt(i), UavAt(i));
    EXPECT_EQ(tracker.samples(), 1000) << rate << " Hz";
  }
  // Slower than the steps and not a divisor: 3 Hz over 10 s of 0.1 s steps
  // takes the 30 samples due in [0, 10), each at the first step after it.
  PoseTrackingParams slow;
  slow.rate_hz = 3.0;
  PoseTracker tracker(slow, 3);
  for (int i = 0; i < 100; ++i) tracker.Observe(i * 0.1, HumanAt(i), UavAt(i));
  EXPECT_EQ(tracker.samples(), 30);
}

TEST(PoseTracker, TheErrorIsUniformWithinTheBoundOnEachAxisAndTheYawIsExact) {
  PoseTrackingParams params;  // the LPS: 10 Hz, +-0.1 m
  const int n = 20000;
  const std::vector<TrackedPoses> tracked = Track(params, 11, n);
  double sum[4] = {0, 0, 0, 0}, sum2[4] = {0, 0, 0, 0}, largest = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d h = tracked[i].human.position - HumanAt(i).position;
    const Eigen::Vector2d u = tracked[i].uav - UavAt(i);
    const double e[4] = {h.x(), h.y(), u.x(), u.y()};
    for (int k = 0; k < 4; ++k) {
      ASSERT_LE(std::abs(e[k]), params.noise_m) << "step " << i << " axis " << k;
      sum[k] += e[k];
      sum2[k] += e[k] * e[k];
      largest = std::max(largest, std::abs(e[k]));
    }
    ASSERT_EQ(tracked[i].human.yaw, HumanAt(i).yaw);
  }
  // Uniform on [-b, b]: mean 0, standard deviation b / sqrt(3). The mean of
  // n draws is within 4 of its standard errors, the spread within 2 %.
  const double sd = params.noise_m / std::sqrt(3.0);
  for (int k = 0; k < 4; ++k) {
    const double mean = sum[k] / n;
    EXPECT_NEAR(mean, 0.0, 4.0 * sd / std::sqrt(n)) << "axis " << k;
    EXPECT_NEAR(std::sqrt(sum2[k] / n - mean * mean), sd, 0.02 * sd) << "axis " << k;
  }
  EXPECT_GT(largest, 0.999 * params.noise_m);  // the draws reach the bound
  // The axes are independent: the errors of x and y do not go together.
  double xy = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d h = tracked[i].human.position - HumanAt(i).position;
    xy += h.x() * h.y();
  }
  EXPECT_NEAR(xy / n / (sd * sd), 0.0, 0.05);
}

TEST(PoseTracker, TheSameSeedGivesTheSameDrawsAndAnotherSeedOthers) {
  const PoseTrackingParams params;
  const std::vector<TrackedPoses> a = Track(params, 42, 200);
  const std::vector<TrackedPoses> b = Track(params, 42, 200);
  const std::vector<TrackedPoses> c = Track(params, 43, 200);
  int differ = 0;
  for (int i = 0; i < 200; ++i) {
    EXPECT_TRUE(Same(a[i], b[i])) << i;
    differ += Same(a[i], c[i]) ? 0 : 1;
  }
  EXPECT_EQ(differ, 200);
}

TEST(PoseTracker, WithoutNoiseItGivesTheTruthExactly) {
  PoseTrackingParams params;
  params.noise_m = 0.0;
  const std::vector<TrackedPoses> tracked = Track(params, 5, 100);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(tracked[i].human.position, HumanAt(i).position) << i;
    EXPECT_EQ(tracked[i].human.yaw, HumanAt(i).yaw) << i;
    EXPECT_EQ(tracked[i].uav, UavAt(i)) << i;
  }
}

TEST(PoseTracker, BadParametersAreRejectedNamingTheField) {
  const auto error = [](double rate, double noise) -> std::string {
    PoseTrackingParams params;
    params.rate_hz = rate;
    params.noise_m = noise;
    try {
      PoseTracker tracker(params, 0);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error(10.0, 0.1), "accepted");
  EXPECT_EQ(error(1000.0, 1.0), "accepted");
  EXPECT_EQ(error(10.0, 0.0), "accepted");
  for (const double rate : {0.0, -1.0, 1001.0, nan}) {
    EXPECT_NE(error(rate, 0.1).find("tracking.rate"), std::string::npos) << rate;
  }
  for (const double noise : {-0.01, 1.5, nan}) {
    EXPECT_NE(error(10.0, noise).find("tracking.noise"), std::string::npos) << noise;
  }
}

}  // namespace
}  // namespace evacsim::engine
