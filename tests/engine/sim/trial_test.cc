// Closed-loop trials on scenes, with the real Ipopt backend, and the sight
// reach (the viewpoint held short of the first wall) the trial gives the guide.
#include "engine/sim/trial.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/humans/cone_human.h"
#include "engine/humans/handoff_follower.h"
#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/evaluation.h"
#include "engine/sim/trajectory_log.h"
#include "engine/world/grid_world.h"
#include "guidance/mapping/occupancy_grid.h"
#include "guidance/mapping/offline_map.h"
#include "guidance/nmpc/nmpc_solver.h"
#include "guidance/solvers/interior_point_solver.h"
#include "guidance/solvers/ipopt_solver.h"
#include "tests/shared_data.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

using testing::TempDir;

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

// The loop knows the person only as a Human: a cone human made outside gives
// the overload's trial step for step, and any other Human can be guided.
TEST(Trial, GuidesTheHumanItIsGiven) {
  const Scene scene = LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/open_area.yaml");
  const TrialSetup setup = MakeTrialSetup(scene);
  const World& world = *setup.world;
  const TrialResult made_inside =
      RunTrial(world, setup.route, setup.config, guidance::MakeStructuredSolver());
  ConeHuman cone(setup.config.human, setup.config.human_start, world);
  const TrialResult given =
      RunTrial(world, setup.route, setup.config, guidance::MakeStructuredSolver(), cone);
  ASSERT_EQ(given.steps.size(), made_inside.steps.size());
  for (size_t i = 0; i < given.steps.size(); ++i) {
    ASSERT_EQ(given.steps[i].human.position, made_inside.steps[i].human.position) << i;
    ASSERT_EQ(given.steps[i].uav, made_inside.steps[i].uav) << i;
  }
  EXPECT_EQ(cone.pose().position, given.steps.back().human.position);

  // A person who walks the route and never looks at the UAV reaches the exit
  // unseeing: the trial's attention is 0.
  HandoffFollowerParams walker;
  walker.noise_sigma_m = 0.0;
  HandoffFollower follower(walker, setup.human_path, world);
  const TrialResult unseeing =
      RunTrial(world, setup.route, setup.config, guidance::MakeStructuredSolver(), follower);
  EXPECT_TRUE(unseeing.reached);
  EXPECT_EQ(unseeing.attention_rate, 0.0);
  EXPECT_GE(unseeing.tmt_s, 28.0);  // 29 m at 1 m/s, less the exit radius
}

TEST(Trial, APersonWhoNeverMovesEndsTheTrialAsStalledAfterStallTime) {
  Scene scene = LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/open_area.yaml");
  scene.human.cone.speed_mps = 0.0;  // a deadlock by construction
  scene.sim.max_time_s = 60.0;
  scene.sim.stall_time_s = 8.0;
  TrialSetup setup = MakeTrialSetup(scene);
  TrialResult r = RunTrial(*setup.world, setup.route, setup.config, guidance::MakeIpoptSolver());
  EXPECT_FALSE(r.reached);
  EXPECT_TRUE(r.stalled);
  EXPECT_NEAR(r.tmt_s, 8.0, 1e-9);
  EXPECT_EQ(r.steps.size(), 80u);
  // Off: the trial runs to max_time and is not called stalled.
  setup.config.stall_time_s = 0.0;
  setup.config.max_time_s = 12.0;
  r = RunTrial(*setup.world, setup.route, setup.config, guidance::MakeIpoptSolver());
  EXPECT_FALSE(r.reached);
  EXPECT_FALSE(r.stalled);
  EXPECT_NEAR(r.tmt_s, 12.0, 1e-9);
}

// A person playing the trial quits: the observer's StopTrial ends it after
// the step it was shown, with the figures of the steps so far.
TEST(Trial, AnObserverThatThrowsStopTrialEndsItAfterThatStep) {
  const Scene scene = LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/open_area.yaml");
  const TrialSetup setup = MakeTrialSetup(scene);
  int shown = 0;
  const TrialResult r =
      RunTrial(*setup.world, setup.route, setup.config, guidance::MakeStructuredSolver(),
               [&](const guidance::Guide&, const TrialStep&) {
                 if (++shown == 20) throw StopTrial();
               });
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.reached);
  EXPECT_FALSE(r.stalled);
  EXPECT_EQ(shown, 20);
  EXPECT_EQ(r.steps.size(), 20u);
  EXPECT_NEAR(r.tmt_s, 20 * setup.config.dt_s, 1e-9);
  EXPECT_EQ(r.guide.solves, 20);
}

TEST(Trial, AWalkingPersonIsNeverStalledEvenWithAShortStallTime) {
  // The person starts 1.5 m behind the UAV and walks at once: moving 0.5 m
  // every few seconds resets the clock.
  Scene scene = LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/open_area.yaml");
  scene.sim.stall_time_s = 5.0;
  const TrialSetup setup = MakeTrialSetup(scene);
  const TrialResult r =
      RunTrial(*setup.world, setup.route, setup.config, guidance::MakeIpoptSolver());
  EXPECT_TRUE(r.reached);
  EXPECT_FALSE(r.stalled);
}

// The person faces back along the route (the UAV starts on the wrong side):
// with viewpoint_ahead the guide's viewpoint lies along the way ahead, and
// with Eq. 1 along the person's heading. Once the person faces the way ahead
// the two agree.
TEST(Trial, TheViewpointLiesAlongTheWayAheadWhileThePersonFacesBack) {
  TempDir dir;
  const auto first_viewpoint = [&](const std::string& yaw, bool ahead) {
    const std::string yaml =
        "world: {ellipses: [{center: [10, 0], axes: [13, 3.0]}]}\n"
        "goal: [20, 0]\n"
        "start: {human: [3, 0, " +
        yaw +
        "], uav: [4.5, 0, 0]}\n"
        "sim: {max_time: 0.1}\n";
    TrialSetup setup = MakeTrialSetup(LoadScene(dir.Write("s.yaml", yaml)));
    setup.config.viewpoint_ahead = ahead;
    Eigen::Vector2d viewpoint = Eigen::Vector2d::Constant(std::nan(""));
    RunTrial(*setup.world, setup.route, setup.config, guidance::MakeIpoptSolver(),
             [&](const guidance::Guide& guide, const TrialStep&) {
               viewpoint = guidance::ViewpointOf(guide.problem().input(),
                                                 setup.config.nmpc.viewpoint_distance);
             });
    return viewpoint;
  };
  // Facing west, back along the route to the exit in the east.
  EXPECT_TRUE(first_viewpoint("3.14159", true).isApprox(Eigen::Vector2d(5.0, 0.0), 1e-6));
  EXPECT_TRUE(first_viewpoint("3.14159", false).isApprox(Eigen::Vector2d(1.0, 0.0), 1e-4));
  // Facing north-east, within 90 degrees of the way ahead: Eq. 1 either way.
  const Eigen::Vector2d ne =
      Eigen::Vector2d(3.0, 0.0) + 2.0 * Eigen::Vector2d(1.0, 1.0).normalized();
  EXPECT_TRUE(first_viewpoint("0.785398", true).isApprox(ne, 1e-5));
  EXPECT_TRUE(first_viewpoint("0.785398", false).isApprox(ne, 1e-5));
}

// A pose source without error that samples every step tells the guide the
// truth: the trial is the untracked one step for step, and what it records as
// tracked is the true positions.
TEST(TrialTracking, AnExactSourceAtTheControlRateFliesTheUntrackedTrial) {
  const Scene scene = LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/open_area.yaml");
  TrialSetup setup = MakeTrialSetup(scene);
  const TrialResult plain =
      RunTrial(*setup.world, setup.route, setup.config, guidance::MakeStructuredSolver());
  setup.config.tracking = PoseTrackingParams{10.0, 0.0};
  const TrialResult tracked =
      RunTrial(*setup.world, setup.route, setup.config, guidance::MakeStructuredSolver());
  EXPECT_TRUE(plain.reached);
  ASSERT_EQ(tracked.steps.size(), plain.steps.size());
  for (size_t i = 0; i < plain.steps.size(); ++i) {
    const TrialStep& s = tracked.steps[i];
    ASSERT_FALSE(plain.steps[i].tracked) << i;
    ASSERT_EQ(s.human.position, plain.steps[i].human.position) << i;
    ASSERT_EQ(s.uav, plain.steps[i].uav) << i;
    ASSERT_TRUE(s.tracked) << i;
    ASSERT_EQ(s.tracked->human.position, s.human.position) << i;
    ASSERT_EQ(s.tracked->human.yaw, s.human.yaw) << i;
    ASSERT_EQ(s.tracked->uav, s.uav.head<2>()) << i;
  }
}

// The columns of a trajectory.csv, by name.
std::map<std::string, std::vector<double>> CsvColumns(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::istringstream header(line); std::getline(header, cell, ',');) names.push_back(cell);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    for (size_t k = 0; k < names.size() && std::getline(row, cell, ','); ++k) {
      columns[names[k]].push_back(std::strtod(cell.c_str(), nullptr));  // 0 for a name
    }
  }
  return columns;
}

// The paper's real corridor as its scene has it, with the LPS: the person is
// guided round the turn to the exit, and the log's tracked positions are the
// true ones within the source's 0.1 m on each axis, but not the true ones.
// (Collisions are not asserted: a UAV that believes itself 0.1 m from where
// it is can graze the wall, as in 2 of seeds 1-20; seed 1 does not.)
TEST(TrialTracking, TheLCorridorWithItsLpsReachesTheExitAndLogsTheTrackedPositions) {
  WorldModel model;
  const Scene scene =
      LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/corridor_l.yaml", &model);
  ASSERT_TRUE(scene.tracking);
  EXPECT_EQ(scene.tracking->rate_hz, 10.0);
  EXPECT_EQ(scene.tracking->noise_m, 0.1);
  const TrialSetup setup = MakeTrialSetup(scene, model);
  const TrialResult r = RunSetupTrial(setup);
  EXPECT_TRUE(r.reached);
  EXPECT_GT(r.attention_rate, 0.9);
  EXPECT_GT(r.steps.back().human.position.y(), 3.0);  // round the turn
  ::testing::Test::RecordProperty("tmt_s", std::to_string(r.tmt_s));
  ::testing::Test::RecordProperty("collisions", r.collisions);
  std::map<std::string, std::vector<double>> log =
      CsvColumns(FormatTrajectoryCsv(r.steps, setup.config.dt_s));
  ASSERT_EQ(log["tracked_uav_y"].size(), r.steps.size());
  constexpr double kRounding = 1e-4;  // both columns are written to 0.1 mm
  int off = 0;
  const int rows = static_cast<int>(r.steps.size());
  for (const char* axis : {"human_x", "human_y", "uav_x", "uav_y"}) {
    const std::vector<double>& truth = log[axis];
    const std::vector<double>& tracked = log[std::string("tracked_") + axis];
    for (int i = 0; i < rows; ++i) {
      EXPECT_LE(std::abs(tracked[i] - truth[i]), 0.1 + kRounding) << axis << " row " << i;
      off += std::abs(tracked[i] - truth[i]) > 1e-3 ? 1 : 0;
    }
  }
  EXPECT_GT(off, 0.9 * 4 * rows) << "the tracked positions are mostly the true ones";
}

// The corridor's one weight for every turn, the paper's 0.1, is what the
// trial's context sum is made of: at its one turn (a quarter turn) twice the
// 2D maps' 0.05.
TEST(TrialContext, TheLCorridorsWeightOfATenthIsTheContextSumTheGuideIsGiven) {
  WorldModel model;
  Scene scene = LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/corridor_l.yaml", &model);
  EXPECT_EQ(scene.guidance.context_weights, (std::array<double, 4>{0.1, 0.1, 0.1, 0.1}));
  ASSERT_EQ(model.map->turns().size(), 1u);
  ASSERT_EQ(model.map->turns()[0].type, guidance::TurnType::kQuarter);
  const Eigen::Vector2d turn = model.map->turns()[0].position;
  const auto largest_sum = [&](const Scene& s, double* at_turn) {
    const TrialSetup setup = MakeTrialSetup(s, model);
    *at_turn = setup.config.context_at(turn);
    double largest = 0.0;
    RunTrial(*setup.world, setup.route, setup.config, guidance::MakeStructuredSolver(),
             [&](const guidance::Guide& guide, const TrialStep&) {
               largest = std::max(largest, guide.problem().input().context_sum);
             });
    return largest;
  };
  double fixed_at_turn = 0.0, paper_at_turn = 0.0;
  EXPECT_DOUBLE_EQ(largest_sum(scene, &fixed_at_turn), 0.1);
  EXPECT_DOUBLE_EQ(fixed_at_turn, 0.1);
  scene.guidance.context_weights = SceneGuidance{}.context_weights;
  EXPECT_DOUBLE_EQ(largest_sum(scene, &paper_at_turn), 0.05);
  EXPECT_DOUBLE_EQ(paper_at_turn, 0.05);
  // R: 5 m back along the corridor the turn is out of the default 3 m, in 6 m.
  const Eigen::Vector2d back = turn - Eigen::Vector2d(5.0, 0.0);
  EXPECT_EQ(MakeTrialSetup(scene, model).config.context_at(back), 0.0);
  scene.guidance.context_radius_m = 6.0;
  EXPECT_DOUBLE_EQ(MakeTrialSetup(scene, model).config.context_at(back), 0.05);
}

TEST(Trial, ANegativeStallTimeIsRejectedNamingIt) {
  TrialConfig config;
  config.stall_time_s = -1.0;
  try {
    config.Validate();
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sim.stall_time"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evacsim::engine

namespace evacsim::engine {
namespace {

// The closed loop on a real map: grid line of sight, the offline map's
// route and turning points, collisions counted by the world.
TEST(TrialOnMapSharedData, DepotGuidedRunReachesTheExitWithoutCollision) {
  const std::filesystem::path depot = testing::SharedData("maps/depot.yaml");
  EVACSIM_REQUIRE_SHARED_DATA(depot);
  const Scene scene = ParseScene("world: {map: " + depot.string() +
                                     "}\n"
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

using guidance::OccupancyGrid;

// A w x h m grid at 0.1 m, occupied but for the free box [x0, x1) x [y0, y1)
// (cell centres inside it).
OccupancyGrid Room(double w, double h, double x0, double y0, double x1, double y1) {
  OccupancyGrid g(int(std::lround(w / 0.1)), int(std::lround(h / 0.1)), 0.1,
                  Eigen::Vector2d::Zero(), OccupancyGrid::kOccupied);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Eigen::Vector2d c = g.CellCenter(x, y);
      if (c.x() >= x0 && c.x() < x1 && c.y() >= y0 && c.y() < y1) {
        g.at(x, y) = OccupancyGrid::kFree;
      }
    }
  }
  return g;
}

// A grid world with its offline map's route from the UAV start to the exit,
// as MakeTrialSetup builds one for a map scene.
struct GridTrial {
  std::unique_ptr<GridWorld> world;
  guidance::Route route;
  TrialConfig config;
};

GridTrial MakeGridTrial(const OccupancyGrid& grid, const Pose2& human, const Pose2& uav,
                        const Eigen::Vector2d& exit, double max_time_s) {
  GridTrial t;
  const guidance::OfflineMap map(grid, guidance::OfflineMapParams{});
  t.world = std::make_unique<GridWorld>(map.grid(), map.blocked());
  const guidance::RouteQuery q = map.Query(uav.position, exit);
  if (q.status != guidance::RouteStatus::kOk) throw std::logic_error(q.message);
  t.route = q.route;
  t.config.human_start = human;
  t.config.uav_start << uav.position, uav.yaw, 0.0, 0.0;
  t.config.exit = exit;
  t.config.max_time_s = max_time_s;
  return t;
}

// The solver does not fail for the time a solve takes on a loaded machine:
// these tests assert what the loop does, not how fast.
std::unique_ptr<guidance::NmpcSolver> PatientSolver() {
  guidance::IpoptSettings settings;
  settings.max_wall_s = 60.0;
  return guidance::MakeIpoptSolver(settings);
}

// The viewpoint reach the trial gave the guide at each step.
std::vector<double> Reaches(const GridTrial& t, TrialResult* result = nullptr) {
  std::vector<double> reach;
  const TrialResult r = RunTrial(*t.world, t.route, t.config, PatientSolver(),
                                 [&](const guidance::Guide& guide, const TrialStep&) {
                                   reach.push_back(guide.problem().input().viewpoint_reach);
                                 });
  if (result) *result = r;
  return reach;
}

// A 3 m wide corridor running north, x in [1, 4): the person stands at
// (2.5, 3) facing east, the wall 1.5 m ahead; the UAV is 1.5 m north of it
// and the exit at the north end.
GridTrial FacingTheWall(double max_time_s = 0.3) {
  return MakeGridTrial(Room(5.0, 14.0, 1.0, 1.0, 4.0, 13.0), Pose2{{2.5, 3.0}, 0.0},
                       Pose2{{2.5, 4.5}, M_PI / 2}, {2.5, 12.0}, max_time_s);
}

TEST(TrialSightReach, FacingAWallOneAndAHalfMetresAheadTheReachIsOneMetre) {
  GridTrial t = FacingTheWall();
  ASSERT_EQ(t.config.viewpoint_margin_m, 0.5);
  ASSERT_EQ(t.config.nmpc.viewpoint_distance, 2.0);
  TrialResult r;
  const std::vector<double> reach = Reaches(t, &r);
  ASSERT_FALSE(reach.empty());
  ASSERT_TRUE(r.steps.front().uav_sees_human);
  EXPECT_NEAR(reach.front(), 1.0, 0.02);  // 1.5 m of clear sight less the 0.5 m margin
  RecordProperty("first_step_reach_m", std::to_string(reach.front()));
  for (double v : reach) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, t.config.nmpc.viewpoint_distance);
  }
}

TEST(TrialSightReach, TheReachIsTheClearSightLessTheMarginUpToRAndNeverBelowZero) {
  {
    GridTrial t = FacingTheWall();
    t.config.viewpoint_margin_m = 0.0;  // the sight ray's full clear length
    const std::vector<double> reach = Reaches(t);
    ASSERT_FALSE(reach.empty());
    EXPECT_NEAR(reach.front(), 1.5, 0.02);
  }
  {
    GridTrial t = FacingTheWall();
    t.config.viewpoint_margin_m = 2.0;  // more than the clear sight
    const std::vector<double> reach = Reaches(t);
    ASSERT_FALSE(reach.empty());
    EXPECT_EQ(reach.front(), 0.0);
  }
  {
    GridTrial t = FacingTheWall();
    t.config.nmpc.viewpoint_distance = 0.8;  // 0.8 + 0.5 < 1.5: r itself
    const std::vector<double> reach = Reaches(t);
    ASSERT_FALSE(reach.empty());
    EXPECT_EQ(reach.front(), 0.8);
  }
}

TEST(TrialSightReach, InOpenSpaceTheReachIsR) {
  // A 28 m room; in 3 s the person stays more than 10 m from every wall.
  GridTrial t = MakeGridTrial(Room(30.0, 30.0, 1.0, 1.0, 29.0, 29.0), Pose2{{10.0, 15.0}, 0.0},
                              Pose2{{11.5, 15.0}, 0.0}, {25.0, 15.0}, 3.0);
  const std::vector<double> reach = Reaches(t);
  ASSERT_EQ(reach.size(), 30u);
  for (size_t i = 0; i < reach.size(); ++i) {
    EXPECT_EQ(reach[i], t.config.nmpc.viewpoint_distance) << "step " << i;
  }
}

TEST(TrialSightReach, ANegativeOrNanMarginIsRejectedNamingIt) {
  for (double margin : {-0.1, std::numeric_limits<double>::quiet_NaN()}) {
    TrialConfig config;
    config.viewpoint_margin_m = margin;
    try {
      config.Validate();
      ADD_FAILURE() << "margin " << margin << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("viewpoint_margin"), std::string::npos) << e.what();
    }
  }
  TrialConfig zero;
  zero.viewpoint_margin_m = 0.0;
  EXPECT_NO_THROW(zero.Validate());
}

// The committed simple and maze scenes, guided with context, through their
// inner corners (where a viewpoint inside a wall, or legs in slivers along the
// walls, would hold the pair until the 600 s cap).
void ExpectSceneReachesTheExit(const std::string& name) {
  const Scene scene = LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/" + name + ".yaml");
  ASSERT_EQ(scene.guidance.method, GuidanceMethod::kContext);
  const TrialSetup setup = MakeTrialSetup(scene);
  ASSERT_TRUE(setup.config.context_at);
  const TrialResult r = RunTrial(*setup.world, setup.route, setup.config, PatientSolver());
  ::testing::Test::RecordProperty(name + "_tmt_s", std::to_string(r.tmt_s));
  ::testing::Test::RecordProperty(name + "_attention_rate", std::to_string(r.attention_rate));
  ::testing::Test::RecordProperty(name + "_brakes", r.guide.brakes);
  EXPECT_TRUE(r.reached) << name << ": tmt " << r.tmt_s;
  EXPECT_LT(r.tmt_s, setup.config.max_time_s);
  EXPECT_EQ(r.collisions, 0);
  ASSERT_FALSE(r.steps.empty());
  const TrialStep& last = r.steps.back();
  EXPECT_LE((last.human.position - scene.goal).norm(), setup.config.exit_radius_m);
  EXPECT_EQ(last.leg, static_cast<int>(setup.route.ellipses.size()) - 1);
  // The person walks no faster than its speed: at least the straight line.
  const double straight = (scene.goal - scene.human_start.position).norm();
  EXPECT_GE(r.tmt_s, (straight - setup.config.exit_radius_m) / setup.config.human.speed_mps);
}

TEST(TrialOnMap, SimpleSceneGuidedRunReachesTheExitWithoutCollision) {
  ExpectSceneReachesTheExit("simple");
}

TEST(TrialOnMap, MazeSceneGuidedRunReachesTheExitWithoutCollision) {
  ExpectSceneReachesTheExit("maze");
}

}  // namespace
}  // namespace evacsim::engine
