#include "engine/sim/handoff_trial.h"

#include <gtest/gtest.h>

#include "engine/world/ellipse_world.h"
#include "engine/world/grid_world.h"
#include "guidance/mapping/offline_map.h"

namespace evacsim::engine {
namespace {

EllipseWorld Corridor() {
  return EllipseWorld({guidance::EllipseFromAxes({10, 0}, 12, 2, 0)});
}

TEST(Handoff, WithoutNoiseWalksThePathAtWalkingSpeed) {
  HandoffConfig c;
  c.noise_sigma_m = 0.0;
  const TrialResult r = RunHandoffTrial(Corridor(), {{0, 0}, {10, 0}, {20, 0}}, c);
  ASSERT_TRUE(r.reached);
  // 20 m at 1 m/s, done within 1 m of the exit: 19 s.
  EXPECT_NEAR(r.tmt_s, 19.0, 0.15);
  for (const TrialStep& s : r.steps) EXPECT_NEAR(s.human.position.y(), 0.0, 1e-12);
}

TEST(Handoff, NoiseHasTheConfiguredSpreadAndComesFromTheSeed) {
  HandoffConfig c;
  c.seed = 5;
  const EllipseWorld world = Corridor();
  const TrialResult a = RunHandoffTrial(world, {{0, 0}, {20, 0}}, c);
  const TrialResult b = RunHandoffTrial(world, {{0, 0}, {20, 0}}, c);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].human.position, b.steps[i].human.position);
  }
  c.seed = 6;
  const TrialResult other = RunHandoffTrial(world, {{0, 0}, {20, 0}}, c);
  EXPECT_NE(other.steps[10].human.position, a.steps[10].human.position);
  // Across-track steps are the noise alone (the path is along x): their
  // spread is sigma, measured over a long run in a wide corridor.
  c.max_time_s = 30.0;
  const TrialResult r = RunHandoffTrial(
      EllipseWorld({guidance::EllipseFromAxes({10, 0}, 400, 400, 0)}), {{0, 0}, {400, 0}}, c);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (size_t i = 1; i < r.steps.size(); ++i) {
    const double dy = r.steps[i].human.position.y() - r.steps[i - 1].human.position.y();
    sum += dy, sum2 += dy * dy, ++n;
  }
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sd, 0.15, 0.02);
  EXPECT_TRUE(a.reached);
}

TEST(Handoff, StaysInFreeSpaceOnAMap) {
  guidance::OccupancyGrid g(200, 60, 0.1, Eigen::Vector2d::Zero(),
                            guidance::OccupancyGrid::kOccupied);
  for (int y = 10; y < 50; ++y) {
    for (int x = 5; x < 195; ++x) g.at(x, y) = guidance::OccupancyGrid::kFree;
  }
  const guidance::OfflineMap map(g, guidance::OfflineMapParams{});
  const GridWorld world(g, map.blocked());
  const guidance::RouteQuery q = map.Query({1.0, 3.0}, {19.0, 3.0});
  ASSERT_EQ(q.status, guidance::RouteStatus::kOk);
  std::vector<Eigen::Vector2d> path = {{1.0, 3.0}};
  path.insert(path.end(), q.route.waypoints.begin(), q.route.waypoints.end());
  HandoffConfig c;
  c.seed = 2;
  const TrialResult r = RunHandoffTrial(world, path, c);
  EXPECT_TRUE(r.reached);
  for (const TrialStep& s : r.steps) EXPECT_TRUE(world.IsFree(s.human.position));
}

TEST(Handoff, RejectsBadInput) {
  HandoffConfig c;
  c.speed_mps = -1.0;
  EXPECT_THROW(RunHandoffTrial(Corridor(), {{0, 0}, {1, 0}}, c), std::invalid_argument);
  EXPECT_THROW(RunHandoffTrial(Corridor(), {{0, 0}}, HandoffConfig{}), std::invalid_argument);
}

}  // namespace
}  // namespace evacsim::engine
