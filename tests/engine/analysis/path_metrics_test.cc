// The per-run figures of `evacsim analyze`: the discrete Fréchet distance on
// hand-computed cases, resampling, the moving average, the peak speed, and a
// whole run with tracking noise.
#include "engine/analysis/path_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace evacsim::engine {
namespace {

TEST(PathMetrics, DiscreteFrechetOnHandComputedCases) {
  // Two parallel lines 1 m apart, point for point.
  EXPECT_DOUBLE_EQ(DiscreteFrechet({{0, 0}, {1, 0}, {2, 0}}, {{0, 1}, {1, 1}, {2, 1}}), 1.0);
  // A detour through (1, 1): the coupling must pair it with (0, 0) or
  // (2, 0), sqrt 2 away either way.
  EXPECT_DOUBLE_EQ(DiscreteFrechet({{0, 0}, {2, 0}}, {{0, 0}, {1, 1}, {2, 0}}), std::sqrt(2.0));
  // The same points walked the other way: the couplings start at the two
  // starts, 2 m apart (the Hausdorff distance would be 0).
  EXPECT_DOUBLE_EQ(DiscreteFrechet({{0, 0}, {1, 0}, {2, 0}}, {{2, 0}, {1, 0}, {0, 0}}), 2.0);
  // A path that lingers: the other may wait, so lingering costs nothing.
  EXPECT_DOUBLE_EQ(DiscreteFrechet({{0, 0}, {0, 0}, {0, 0}, {3, 0}}, {{0, 0}, {3, 0}}), 0.0);
  EXPECT_THROW(DiscreteFrechet({}, {{0, 0}}), std::invalid_argument);
}

TEST(PathMetrics, ResamplingIsLinearBetweenSamplesAndStopsAtTheLast) {
  const std::vector<PathPoint> p = ResampleUniform({0.0, 1.0, 3.0}, {{0, 0}, {1, 2}, {3, 2}}, 0.5);
  ASSERT_EQ(p.size(), 7u);  // 0, 0.5, ..., 3
  EXPECT_NEAR(p[1][0], 0.5, 1e-12);
  EXPECT_NEAR(p[1][1], 1.0, 1e-12);
  EXPECT_NEAR(p[4][0], 2.0, 1e-12);
  EXPECT_NEAR(p[4][1], 2.0, 1e-12);
  EXPECT_NEAR(p[6][0], 3.0, 1e-12);
}

TEST(PathMetrics, TheMovingAverageKeepsARampAndTakesOutNoise) {
  std::vector<PathPoint> ramp, noise;
  for (int i = 0; i < 200; ++i) {
    ramp.push_back({0.1 * i, 1.0});
    noise.push_back({i % 2 ? 0.1 : -0.1, 0.0});
  }
  const std::vector<PathPoint> r = MovingAverage(ramp, 0.1, 5.0);
  for (int i = 25; i < 175; ++i) EXPECT_NEAR(r[i][0], 0.1 * i, 1e-9) << i;  // full windows
  EXPECT_NEAR(r[0][0], 0.1 * 12.5, 1e-9);                                   // samples 0..25
  const std::vector<PathPoint> n = MovingAverage(noise, 0.1, 5.0);
  for (int i = 25; i < 175; ++i) EXPECT_LE(std::abs(n[i][0]), 0.1 / 51 + 1e-12) << i;
  EXPECT_NEAR(MovingAverage(ramp, 0.1, 0.0)[7][0], ramp[7][0], 1e-12);  // no window: as given
}

TEST(PathMetrics, PeakSpeedOfAUniformWalkIsItsSpeed) {
  std::vector<PathPoint> walk;
  for (int i = 0; i < 50; ++i) walk.push_back({0.12 * i, 0.0});
  EXPECT_NEAR(PeakSpeed(walk, 0.1), 1.2, 1e-12);
  EXPECT_NEAR(PeakSpeed({{0, 0}, {0.3, 0.4}}, 0.5), 1.0, 1e-12);
  EXPECT_EQ(PeakSpeed({{0, 0}}, 0.1), 0.0);
}

// A person walking 24 m at 1 m/s and a robot 0.5 m to the side, each tracked
// at 10 Hz with +-10 cm of uniform noise (the paper's LPS): after the 5 s
// average the Fréchet distance is the offset and the peak speed the walk's.
TEST(PathMetrics, AWholeNoisyRunGivesTheOffsetAndTheWalkingSpeed) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.1, 0.1);
  RunPaths run;
  for (int i = 0; i <= 240; ++i) {
    const double t = 0.1 * i;
    run.t.push_back(t);
    run.human.push_back({t + noise(rng), noise(rng)});
    run.robot.push_back({t + noise(rng), 0.5 + noise(rng)});
  }
  const RunMetrics m = AnalyzeRun(run);
  EXPECT_NEAR(m.frechet_m, 0.5, 0.05);
  EXPECT_NEAR(m.max_speed_mps, 1.0, 0.05);
  // Unsmoothed, the noise shows: speeds far above the walk's.
  PathMetricsParams raw;
  raw.window_s = 0.0;
  EXPECT_GT(AnalyzeRun(run, raw).max_speed_mps, 1.5);
  raw.step_s = 0.0;
  EXPECT_THROW(AnalyzeRun(run, raw), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
