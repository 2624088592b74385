// Closed-loop trials on scenes, with the real Ipopt backend.
#include "engine/trial.h"

#include <gtest/gtest.h>

#include <string>

#include "engine/scene.h"
#include "engine/trajectory_log.h"
#include "guidance/nmpc_solver.h"

namespace evacsim::engine {
namespace {

TEST(Trial, GuidesThePersonAcrossTheOpenAreaToTheExit) {
  const Scene scene = LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/open_area.yaml");
  const TrialSetup setup = MakeTrialSetup(scene);
  const TrialResult result =
      RunTrial(*setup.world, setup.route, setup.config, guidance::MakeIpoptSolver());
  EXPECT_TRUE(result.reached);
  EXPECT_GT(result.attention_rate, 0.8);
  EXPECT_EQ(result.collisions, 0);
  ASSERT_FALSE(result.steps.empty());
  const TrialStep& last = result.steps.back();
  EXPECT_LE((last.human.position - scene.goal).norm(), setup.config.exit_radius_m);
  // The person walked the 29 m at no more than 1 m/s, so it took at least 28 s
  // (and the exit radius); the UAV flew every leg of the route.
  EXPECT_GE(result.tmt_s, 28.0);
  EXPECT_LT(result.tmt_s, setup.config.max_time_s);
  EXPECT_EQ(last.leg, static_cast<int>(setup.route.ellipses.size()) - 1);
  EXPECT_EQ(result.guide.brakes, 0);
  // Each step is one solve; the log's last row is at tmt_s.
  EXPECT_EQ(result.guide.solves, static_cast<int>(result.steps.size()));
  const std::string csv = FormatTrajectoryCsv(result.steps, setup.config.dt_s);
  const std::string last_row = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_NEAR(std::stod(last_row), result.tmt_s, 1e-9);
}

}  // namespace
}  // namespace evacsim::engine

namespace evacsim::engine {
namespace {

// The closed loop on a real map: grid line of sight, the offline map's
// route and turning points, collisions counted by the world.
TEST(TrialOnMap, DepotGuidedRunReachesTheExitWithoutCollision) {
  const Scene scene = ParseScene("world: {map: " + std::string(EVACSIM_SHARED_DIR) +
                                     "/data/maps/depot.yaml}\n"
                                     "goal: [14.0, 3.0]\n"
                                     "start: {human: [3.0, 3.0, 0.0], uav: [4.5, 3.0, 0.0]}\n"
                                     "sim: {max_time: 60}\n",
                                 "depot_trial.yaml");
  const TrialSetup setup = MakeTrialSetup(scene);
  const TrialResult r =
      RunTrial(*setup.world, setup.route, setup.config, guidance::MakeIpoptSolver());
  EXPECT_TRUE(r.reached) << "tmt " << r.tmt_s;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.attention_rate, 0.8);
  EXPECT_EQ(r.guide.brakes, 0);
}

}  // namespace
}  // namespace evacsim::engine
