#include "engine/scene/scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <map>
#include <string>
#include <vector>

#include "engine/scene/trial_builder.h"
#include "engine/world/ellipse_world.h"
#include "tests/shared_data.h"
#include "tests/temp_dir.h"

namespace evacsim::engine {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::TempDir;

const std::string kOpenArea = std::string(EVACSIM_SOURCE_DIR) + "/scenes/open_area.yaml";

TEST(Scene, LoadsTheDefaultOpenArea) {
  const Scene scene = LoadScene(kOpenArea);
  EXPECT_EQ(scene.file, kOpenArea);
  EXPECT_EQ(scene.base_dir, std::filesystem::path(EVACSIM_SOURCE_DIR) / "scenes");
  ASSERT_EQ(scene.world.kind, WorldKind::kEllipses);
  ASSERT_EQ(scene.world.ellipses.size(), 3u);
  EXPECT_EQ(scene.world.ellipses[1].center, Eigen::Vector2d(20.0, 12.0));
  EXPECT_EQ(scene.world.ellipses[1].axes, Eigen::Vector2d(10.0, 11.5));
  EXPECT_GT(scene.world.ellipses[1].line, 0);
  EXPECT_EQ(scene.goal, Eigen::Vector2d(33.0, 16.0));
  EXPECT_EQ(scene.human_start.position, Eigen::Vector2d(5.0, 8.0));
  EXPECT_EQ(scene.uav_start.position, Eigen::Vector2d(6.5, 8.0));
  EXPECT_EQ(scene.guidance.method, GuidanceMethod::kContext);
  EXPECT_EQ(scene.human.model, HumanModel::kCone);
  // The exit is 25-30 m from the start.
  const double distance = (scene.goal - scene.human_start.position).norm();
  EXPECT_GT(distance, 25.0);
  EXPECT_LT(distance, 30.0);
}

// The file says its values are the built-in defaults; keep it true.
TEST(Scene, OpenAreaSpellsOutTheDefaults) {
  const Scene scene = LoadScene(kOpenArea);
  const guidance::NmpcParams p;
  const guidance::NmpcParams& s = scene.guidance.nmpc;
  EXPECT_EQ(s.viewpoint_distance, p.viewpoint_distance);
  EXPECT_EQ(s.control_weight, p.control_weight);
  EXPECT_EQ(s.beta, p.beta);
  EXPECT_EQ(s.c, p.c);
  EXPECT_EQ(s.gamma, p.gamma);
  EXPECT_EQ(s.steps, p.steps);
  EXPECT_EQ(s.horizon_s, p.horizon_s);
  EXPECT_EQ(s.bounds.v_max, p.bounds.v_max);
  EXPECT_EQ(s.bounds.omega_max, p.bounds.omega_max);
  EXPECT_EQ(s.bounds.a_max, p.bounds.a_max);
  EXPECT_EQ(s.bounds.alpha_max, p.bounds.alpha_max);
  EXPECT_EQ(s.personal_space, p.personal_space);
  EXPECT_EQ(s.personal_space_weight, p.personal_space_weight);
  const TrialConfig t;
  EXPECT_EQ(scene.guidance.lookahead_m, t.lookahead_m);
  EXPECT_EQ(scene.guidance.viewpoint_margin_m, t.viewpoint_margin_m);
  EXPECT_EQ(scene.guidance.viewpoint_ahead, t.viewpoint_ahead);
  // The solver is left to evacsim's default, so that the default can change
  // without the file.
  EXPECT_EQ(scene.guidance.solver, kDefaultSolver);
  EXPECT_EQ(t.solver, kDefaultSolver);
  EXPECT_EQ(scene.sim.stall_time_s, t.stall_time_s);
  EXPECT_EQ(scene.guidance.context_sum, t.context_sum);
  EXPECT_EQ(scene.guidance.context_weights, SceneGuidance{}.context_weights);
  EXPECT_FALSE(scene.tracking);  // shown commented out: absent is exact poses
  EXPECT_FALSE(t.tracking);
  EXPECT_EQ(scene.sim.dt_s, t.dt_s);
  EXPECT_EQ(scene.sim.max_time_s, t.max_time_s);
  EXPECT_EQ(scene.sim.seed, t.seed);
  const ConeHumanParams h;
  EXPECT_EQ(scene.human.cone.fov_deg, h.fov_deg);
  EXPECT_EQ(scene.human.cone.range_m, h.range_m);
  EXPECT_EQ(scene.human.cone.speed_mps, h.speed_mps);
  EXPECT_EQ(scene.human.cone.stop_distance_m, h.stop_distance_m);
  EXPECT_EQ(scene.human.cone.scan_rate_rps, h.scan_rate_rps);
}

TEST(Scene, OpenAreaBecomesATrialSetup) {
  const Scene scene = LoadScene(kOpenArea);
  const TrialSetup setup = MakeTrialSetup(scene);
  EXPECT_EQ(dynamic_cast<const EllipseWorld&>(*setup.world).ellipses().size(), 3u);
  // UAV start in the west ellipse only, exit in the east one only: a chain of three.
  ASSERT_EQ(setup.route.ellipses.size(), 3u);
  ASSERT_EQ(setup.route.waypoints.size(), 3u);
  for (size_t i = 0; i + 1 < setup.route.ellipses.size(); ++i) {
    EXPECT_TRUE(setup.route.ellipses[i].Contains(setup.route.waypoints[i])) << i;
    EXPECT_TRUE(setup.route.ellipses[i + 1].Contains(setup.route.waypoints[i])) << i;
  }
  EXPECT_EQ(setup.route.waypoints.back(), scene.goal);
  EXPECT_EQ(setup.config.exit, scene.goal);
  EXPECT_EQ(setup.config.human_start.position, scene.human_start.position);
  EXPECT_EQ(setup.config.uav_start.head<2>(), scene.uav_start.position);
  EXPECT_EQ(setup.config.uav_start[3], 0.0);  // at rest
  EXPECT_EQ(setup.config.uav_start[4], 0.0);
}

TEST(Scene, NoContextMethodSwitchesTheContextCostOff) {
  Scene scene = LoadScene(kOpenArea);
  scene.guidance.context_sum = 0.3;
  EXPECT_EQ(MakeTrialSetup(scene).config.context_sum, 0.3);
  ASSERT_TRUE(ParseGuidanceMethod("no-context", &scene.guidance.method));
  EXPECT_EQ(MakeTrialSetup(scene).config.context_sum, 0.0);
  EXPECT_FALSE(ParseGuidanceMethod("greedy", &scene.guidance.method));
  EXPECT_STREQ(ToString(GuidanceMethod::kNoContext), "no-context");
}

TEST(Scene, SolverNamesParseBackToTheirKind) {
  for (SolverKind kind : {SolverKind::kIpopt, SolverKind::kStructured}) {
    SolverKind parsed = kind == SolverKind::kIpopt ? SolverKind::kStructured : SolverKind::kIpopt;
    EXPECT_TRUE(ParseSolverKind(ToString(kind), &parsed)) << ToString(kind);
    EXPECT_EQ(parsed, kind);
  }
  EXPECT_STREQ(ToString(SolverKind::kIpopt), "ipopt");
  EXPECT_STREQ(ToString(SolverKind::kStructured), "structured");
  SolverKind kind = SolverKind::kStructured;
  EXPECT_FALSE(ParseSolverKind("Ipopt", &kind));
  EXPECT_FALSE(ParseSolverKind("", &kind));
  EXPECT_EQ(kind, SolverKind::kStructured);  // untouched
}

TEST(Scene, RelativePathsResolveAgainstTheSceneFolder) {
  TempDir dir;
  std::filesystem::create_directories(dir / "sub");
  const std::string yaml =
      "world: {ellipses: [{center: [0, 0], axes: [10, 5]}]}\n"
      "goal: [8, 0]\n"
      "start: {human: [-8, 0, 0], uav: [-7, 0, 0]}\n";
  const Scene scene = LoadScene(dir.Write("sub/s.yaml", yaml));
  EXPECT_EQ(scene.Resolve("maps/m.yaml"), dir / "sub/maps/m.yaml");
  EXPECT_EQ(scene.Resolve("/abs/m.yaml"), std::filesystem::path("/abs/m.yaml"));
  // Only world, goal and start are required: everything else is the default.
  EXPECT_EQ(scene.guidance.nmpc.steps, guidance::NmpcParams{}.steps);
  EXPECT_EQ(scene.human.cone.range_m, ConeHumanParams{}.range_m);
}

TEST(Scene, ReadsEveryParameter) {
  TempDir dir;
  const std::string yaml =
      "world:\n"
      "  ellipses:\n"
      "    - {center: [0, 0], axes: [10, 5], angle_deg: 30}\n"
      "goal: [1, 1]\n"
      "start: {human: [-1, 0, 0.5], uav: [0, 0, -0.5]}\n"
      "guidance: {method: no-context, viewpoint_distance: 1.5, control_weight: 0.2,\n"
      "  lookahead: 4, beta: 3, c: 2, gamma: 0.9, steps: 20, horizon: 4, v_max: 1.8,\n"
      "  omega_max: 1.2, a_max: 1.1, alpha_max: 2.5, context_sum: 0.15, viewpoint: heading,\n"
      "  viewpoint_margin: 0.4, personal_space: 1.1, personal_space_weight: 2,\n"
      "  solver: structured}\n"
      "human: {model: cone, fov_deg: 120, range: 6, speed: 1.2, stop_distance: 0.8,\n"
      "  scan_rate: 0.5}\n"
      "sim: {dt: 0.05, max_time: 60, stall_time: 30, seed: 42}\n";
  const Scene s = LoadScene(dir.Write("all.yaml", yaml));
  EXPECT_EQ(s.world.ellipses[0].angle_deg, 30.0);
  EXPECT_EQ(s.world.ellipses[0].line, 3);
  EXPECT_EQ(s.lines.goal, 4);
  EXPECT_EQ(s.human_start.yaw, 0.5);
  EXPECT_EQ(s.uav_start.yaw, -0.5);
  EXPECT_EQ(s.guidance.method, GuidanceMethod::kNoContext);
  EXPECT_EQ(s.guidance.nmpc.viewpoint_distance, 1.5);
  EXPECT_EQ(s.guidance.nmpc.control_weight, 0.2);
  EXPECT_EQ(s.guidance.lookahead_m, 4.0);
  EXPECT_EQ(s.guidance.nmpc.beta, 3.0);
  EXPECT_EQ(s.guidance.nmpc.c, 2.0);
  EXPECT_EQ(s.guidance.nmpc.gamma, 0.9);
  EXPECT_EQ(s.guidance.nmpc.steps, 20);
  EXPECT_EQ(s.guidance.nmpc.horizon_s, 4.0);
  EXPECT_EQ(s.guidance.nmpc.bounds.v_max, 1.8);
  EXPECT_EQ(s.guidance.nmpc.bounds.omega_max, 1.2);
  EXPECT_EQ(s.guidance.nmpc.bounds.a_max, 1.1);
  EXPECT_EQ(s.guidance.nmpc.bounds.alpha_max, 2.5);
  EXPECT_EQ(s.guidance.context_sum, 0.15);
  EXPECT_FALSE(s.guidance.viewpoint_ahead);
  EXPECT_EQ(s.guidance.viewpoint_margin_m, 0.4);
  EXPECT_EQ(s.guidance.nmpc.personal_space, 1.1);
  EXPECT_EQ(s.guidance.nmpc.personal_space_weight, 2.0);
  EXPECT_EQ(s.guidance.solver, SolverKind::kStructured);
  EXPECT_EQ(s.human.cone.fov_deg, 120.0);
  EXPECT_EQ(s.human.cone.range_m, 6.0);
  EXPECT_EQ(s.human.cone.speed_mps, 1.2);
  EXPECT_EQ(s.human.cone.stop_distance_m, 0.8);
  EXPECT_EQ(s.human.cone.scan_rate_rps, 0.5);
  EXPECT_EQ(s.sim.dt_s, 0.05);
  EXPECT_EQ(s.sim.max_time_s, 60.0);
  EXPECT_EQ(s.sim.stall_time_s, 30.0);
  EXPECT_EQ(s.sim.seed, 42u);
  // The ellipse is turned: its long axis runs at 30 degrees.
  const TrialSetup setup = MakeTrialSetup(s);
  EXPECT_EQ(setup.config.solver, SolverKind::kStructured);
  const Eigen::Vector2d along(9.0 * std::cos(M_PI / 6), 9.0 * std::sin(M_PI / 6));
  EXPECT_TRUE(setup.world->IsFree(along));
  EXPECT_FALSE(setup.world->IsFree(Eigen::Vector2d(9.0, -1.0)));
}

// guidance.context_weights, one number or four, and the pose source: as
// written, into the trial's configuration; absent, the paper's four weights
// and exact poses.
TEST(Scene, ReadsTheContextWeightsAndThePoseSource) {
  TempDir dir;
  const std::string base =
      "world: {ellipses: [{center: [0, 0], axes: [10, 5]}]}\n"
      "goal: [8, 0]\n"
      "start: {human: [-8, 0, 0], uav: [-7, 0, 0]}\n";
  const Scene plain = LoadScene(dir.Write("plain.yaml", base));
  EXPECT_EQ(plain.guidance.context_weights, (std::array<double, 4>{0.05, 0.10, 0.15, 0.20}));
  EXPECT_EQ(plain.guidance.context_radius_m, 3.0);
  EXPECT_FALSE(plain.tracking);
  EXPECT_FALSE(MakeTrialSetup(plain).config.tracking);

  const Scene four =
      LoadScene(dir.Write("four.yaml", base + "guidance: {context_weights: [0.1, 0.2, 0.3, 0.4], "
                                              "context_radius: 8}\n"
                                              "tracking: {rate: 5, noise: 0.05}\n"));
  EXPECT_EQ(four.guidance.context_weights, (std::array<double, 4>{0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(four.guidance.context_radius_m, 8.0);
  ASSERT_TRUE(four.tracking);
  EXPECT_EQ(four.tracking->rate_hz, 5.0);
  EXPECT_EQ(four.tracking->noise_m, 0.05);
  const TrialSetup setup = MakeTrialSetup(four);
  ASSERT_TRUE(setup.config.tracking);
  EXPECT_EQ(setup.config.tracking->rate_hz, 5.0);
  EXPECT_EQ(setup.config.tracking->noise_m, 0.05);

  const Scene one =
      LoadScene(dir.Write("one.yaml", base + "guidance: {context_weights: 0.1}\ntracking: {}\n"));
  EXPECT_EQ(one.guidance.context_weights, (std::array<double, 4>{0.1, 0.1, 0.1, 0.1}));
  ASSERT_TRUE(one.tracking);  // an empty section is the paper's LPS
  EXPECT_EQ(one.tracking->rate_hz, 10.0);
  EXPECT_EQ(one.tracking->noise_m, 0.1);
}

// A bad scene: which line of kBase to change (1-based; 0 appends one), the
// new text, and the message that must follow "FILE:LINE: ".
struct BadCase {
  const char* name;
  int line;
  const char* text;
  int error_line;  // 0: the message has no line
  const char* message;
};

// Lines of the valid base scene.
const std::vector<std::string> kBase = {
    "world:",                                 // 1
    "  ellipses:",                            // 2
    "    - {center: [0, 0], axes: [10, 5]}",  // 3
    "goal: [8, 0]",                           // 4
    "start:",                                 // 5
    "  human: [-8, 0, 0]",                    // 6
    "  uav: [-7, 0, 0]",                      // 7
    "human:",                                 // 8
    "  speed: 1.0",                           // 9
    "guidance:",                              // 10
    "  method: context",                      // 11
    "sim:",                                   // 12
    "  dt: 0.1",                              // 13
};

const BadCase kBadCases[] = {
    {"UnknownKey", 9, "  speeed: 1.0", 9,
     "unknown key 'speeed' in 'human' (did you mean 'speed'?)"},
    {"UnknownTopLevelKey", 0, "route: [[0, 0], [8, 0]]", 14, "unknown key 'route' in the scene"},
    {"UnknownEllipseKey", 3, "    - {center: [0, 0], axes: [10, 5], angel_deg: 3}", 3,
     "unknown key 'angel_deg' in 'world.ellipses[0]' (did you mean 'angle_deg'?)"},
    {"DuplicateKey", 0, "  dt: 0.2", 14, "duplicate key 'dt' in 'sim'"},
    {"MalformedYaml", 9, "  speed: 1.0: 2", 9, "illegal map value"},
    {"BadIndentation", 7, "   uav: [-7, 0, 0]", 7, "end of map not found"},
    {"TextForNumber", 13, "  dt: fast", 13, "'sim.dt' must be a number (got 'fast')"},
    {"ListForNumber", 13, "  dt: [0.1]", 13, "'sim.dt' must be a number (got a list of 1)"},
    {"NoValue", 13, "  dt:", 13, "'sim.dt' must be a number (got nothing)"},
    {"NaN", 13, "  dt: .nan", 13, "'sim.dt' must be a finite number (got '.nan')"},
    {"ZeroDt", 13, "  dt: 0", 13, "'sim.dt' must be > 0 (got '0')"},
    {"NegativeSpeed", 9, "  speed: -1", 9, "'human.speed' must be >= 0 (got '-1')"},
    {"NegativeFov", 9, "  fov_deg: -90", 9, "'human.fov_deg' must be in (0, 360] (got '-90')"},
    {"UnknownHumanModel", 9, "  model: robot", 9,
     "'human.model' must be cone, vision or keys (got 'robot')"},
    {"VisionInA2DWorld", 9, "  model: vision", 0,
     "human.model vision looks at a rendered view: it needs a mesh world (world.mesh)"},
    {"KeysWithoutAFile", 9, "  model: keys", 0,
     "human.model keys needs human.keys_file (the key file to replay)"},
    {"PerceptionRateTooHigh", 9, "  perception_rate: 1000", 9,
     "'human.perception_rate' must be in [1, 100] Hz (got '1000')"},
    {"ZeroTurnRate", 9, "  turn_rate: 0", 9,
     "'human.turn_rate' must be in (0, 20] rad/s (got '0')"},
    {"OddPerceptionWidth", 0, "render: {perception: {width: 321}}", 14,
     "'render.perception.width' must be an even number of pixels in [16, 8192]"},
    {"UnknownMethod", 11, "  method: greedy", 11,
     "'guidance.method' must be context, no-context or hand-off (got 'greedy')"},
    {"UnknownViewpointRule", 11, "  viewpoint: sideways", 11,
     "'guidance.viewpoint' must be ahead or heading (got 'sideways')"},
    {"UnknownSolver", 11, "  solver: foo", 11,
     "'guidance.solver' must be ipopt or structured (got 'foo')"},
    {"SolverNotAName", 11, "  solver: [ipopt]", 11,
     "'guidance.solver' must be a name (got a list of 1)"},
    {"ThreeContextWeights", 11, "  context_weights: [0.1, 0.2, 0.3]", 11,
     "'guidance.context_weights' must be [quarter, T, cross, other], a list of 4 numbers (got a "
     "list of 3)"},
    {"NegativeContextWeight", 11, "  context_weights: [0.1, -0.2, 0.3, 0.4]", 11,
     "'guidance.context_weights' must be numbers in [0, 10] (got '-0.2')"},
    {"ContextWeightOnItsOwnLine", 11,
     "  context_weights:\n    - 0.1\n    - 0.2\n    - 0.3\n    - 11", 15,
     "'guidance.context_weights' must be numbers in [0, 10] (got '11')"},
    {"ContextWeightTooLarge", 11, "  context_weights: 11", 11,
     "'guidance.context_weights' must be in [0, 10] (got '11')"},
    {"ContextWeightNotANumber", 11, "  context_weights: heavy", 11,
     "'guidance.context_weights' must be a number (got 'heavy')"},
    {"ContextWeightNaN", 11, "  context_weights: [0.1, .nan, 0.1, 0.1]", 11,
     "'guidance.context_weights[1]' must be a finite number (got '.nan')"},
    {"ZeroContextRadius", 11, "  context_radius: 0", 11,
     "'guidance.context_radius' must be > 0 (got '0')"},
    {"ZeroTrackingRate", 0, "tracking: {rate: 0}", 14,
     "'tracking.rate' must be in (0, 1000] Hz (got '0')"},
    {"TrackingNoiseTooLarge", 0, "tracking: {noise: 2}", 14,
     "'tracking.noise' must be in [0, 1] m (got '2')"},
    {"NegativeTrackingNoise", 0, "tracking: {rate: 10, noise: -0.1}", 14,
     "'tracking.noise' must be in [0, 1] m (got '-0.1')"},
    {"UnknownTrackingKey", 0, "tracking: {rate: 10, nosie: 0.1}", 14,
     "unknown key 'nosie' in 'tracking' (did you mean 'noise'?)"},
    {"TrackingNotAMapping", 0, "tracking: lps", 14,
     "'tracking' must be a mapping of keys to values"},
    {"NegativePersonalSpace", 11, "  personal_space: -1", 11,
     "'guidance.personal_space' must be >= 0 (got '-1')"},
    {"NegativeStallTime", 13, "  stall_time: -5", 13, "'sim.stall_time' must be >= 0 (got '-5')"},
    {"FractionalSteps", 11, "  steps: 4.5", 11, "'guidance.steps' must be an integer (got '4.5')"},
    {"GammaAboveOne", 11, "  gamma: 1.5", 11, "'guidance.gamma' must be in [0, 1] (got '1.5')"},
    {"NegativeSeed", 13, "  seed: -3", 13, "'sim.seed' must be an integer >= 0 (got '-3')"},
    {"ShortGoal", 4, "goal: [8]", 4,
     "'goal' must be [x, y], a list of 2 numbers (got a list of 1)"},
    {"PoseWithoutYaw", 7, "  uav: [-7, 0]", 7,
     "'start.uav' must be [x, y, yaw], a list of 3 numbers (got a list of 2)"},
    {"ZeroAxis", 3, "    - {center: [0, 0], axes: [10, 0]}", 3,
     "'world.ellipses[0].axes' must be two semi-axes > 0 (got '0')"},
    {"MissingGoal", 4, "", 0, "missing key 'goal'"},
    {"MissingUavStart", 7, "", 5, "missing key 'uav' in 'start'"},
    {"MapAndEllipses", 3, "  map: maps/simple.yaml", 3,
     "'world' takes one of 'ellipses', 'map' and 'mesh', not several"},
    {"UavStartOutside", 7, "  uav: [-12, 0, 0]", 7,
     "start.uav (-12, 0) is outside the free space (in no world ellipse)"},
    {"HumanStartOutside", 6, "  human: [0, 6, 0]", 6,
     "start.human (0, 6) is outside the free space (in no world ellipse)"},
    {"GoalOutside", 4, "goal: [30, 0]", 4,
     "goal (30, 0) is outside the free space (in no world ellipse)"},
};

// The base scene with one line replaced (line > 0; an empty text drops it)
// or appended (line 0).
std::string MakeText(const BadCase& c) {
  std::vector<std::string> lines = kBase;
  if (c.line == 0) {
    lines.push_back(c.text);
  } else {
    lines[c.line - 1] = c.text;
  }
  std::string out;
  for (const auto& l : lines) {
    if (!l.empty()) out += l + "\n";
  }
  return out;
}

class BadScene : public ::testing::TestWithParam<BadCase> {};

// The one-line message of the SceneError that loading `path` throws.
std::string LoadError(const std::filesystem::path& path) {
  try {
    LoadScene(path);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_P(BadScene, GivesFileLineAndProblem) {
  const BadCase& c = GetParam();
  TempDir dir;
  const auto path = dir.Write("bad.yaml", MakeText(c));
  const std::string error = LoadError(path);
  const std::string where =
      path.string() + (c.error_line > 0 ? ":" + std::to_string(c.error_line) : "") + ": ";
  EXPECT_EQ(error, where + c.message) << "scene:\n" << MakeText(c);
  EXPECT_EQ(error.find('\n'), std::string::npos);
}

TEST(Scene, TheBaseOfTheBadScenesIsValid) {
  TempDir dir;
  std::string text;
  for (const auto& l : kBase) text += l + "\n";
  EXPECT_NO_THROW(LoadScene(dir.Write("base.yaml", text)));
}

std::string CaseName(const ::testing::TestParamInfo<BadCase>& info) {
  return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(Scene, BadScene, ::testing::ValuesIn(kBadCases), CaseName);

TEST(Scene, UnreachableGoalIsAnErrorNamingTheGoalLine) {
  TempDir dir;
  const std::string yaml =
      "world:\n"
      "  ellipses:\n"
      "    - {center: [0, 0], axes: [10, 5]}\n"
      "    - {center: [25, 0], axes: [5, 5]}\n"
      "goal: [25, 0]\n"
      "start: {human: [-8, 0, 0], uav: [-7, 0, 0]}\n";
  const auto path = dir.Write("islands.yaml", yaml);
  EXPECT_EQ(LoadError(path), path.string() +
                                 ":5: goal (25, 0) cannot be reached from start.uav: no chain of "
                                 "overlapping world ellipses joins them");
}

TEST(Scene, TheKeyFilePersonReadsTheirKeyFileBesideTheScene) {
  TempDir dir;
  std::string text;
  for (const auto& l : kBase) {
    text += l == "human:" ? l + "\n  model: keys\n  keys_file: walk.keys\n  turn_rate: 0.7\n"
                          : l + "\n";
  }
  dir.Write("walk.keys", "0.5 press forward\n2.0 release forward\n");
  const auto path = dir.Write("keys.yaml", text);
  const TrialSetup setup = MakeTrialSetup(LoadScene(path));
  EXPECT_EQ(setup.person.model, HumanModel::kKeys);
  EXPECT_EQ(setup.person.keys.turn_rate_rps, 0.7);
  ASSERT_EQ(setup.person.key_script.holds.size(), 1u);
  EXPECT_EQ(setup.person.key_script.holds[0].press_s, 0.5);
  EXPECT_EQ(setup.person.key_script.holds[0].release_s, 2.0);
  // A bad key file fails the load with its own file and line.
  const auto keys = dir.Write("walk.keys", "0.5 press forward\n0.1 release forward\n");
  const std::string error = LoadError(path);
  EXPECT_EQ(error.rfind(keys.string() + ":2: ", 0), 0u) << error;
}

TEST(Scene, MissingFileCannotBeRead) {
  TempDir dir;
  const auto path = dir / "nowhere.yaml";
  EXPECT_EQ(LoadError(path), path.string() + ": cannot read scene: No such file or directory");
  EXPECT_EQ(LoadError(dir.path()), dir.path().string() + ": cannot read scene: Is a directory");
}

TEST(Scene, EmptyFileIsAnError) {
  TempDir dir;
  const auto path = dir.Write("empty.yaml", "");
  EXPECT_EQ(LoadError(path),
            path.string() + ": the scene is empty (expected world, goal and start)");
  const auto list = dir.Write("list.yaml", "- 1\n- 2\n");
  EXPECT_EQ(LoadError(list), list.string() + ": the scene must be a mapping of keys to values");
}

}  // namespace
}  // namespace evacsim::engine

namespace evacsim::engine {
namespace {

const std::filesystem::path kDepotYaml = evacsim::testing::SharedData("maps/depot.yaml");

// A scene on the real depot map (../shared/data), by its absolute path.
std::string DepotScene(const std::string& goal, const std::string& method = "context") {
  return "world: {map: " + kDepotYaml.string() +
         "}\n"
         "goal: " +
         goal +
         "\n"
         "start: {human: [3.0, 3.0, 0.0], uav: [4.5, 3.0, 0.0]}\n"
         "guidance: {method: " +
         method + "}\n";
}

TEST(SceneMapWorldSharedData, DepotSceneRoutesOverTheOfflineMapWithContext) {
  EVACSIM_REQUIRE_SHARED_DATA(kDepotYaml);
  const Scene scene = ParseScene(DepotScene("[14.0, 3.0]"), "depot_scene.yaml");
  EXPECT_EQ(scene.world.kind, WorldKind::kMap);
  const TrialSetup setup = MakeTrialSetup(scene);
  ASSERT_NE(setup.map, nullptr);
  EXPECT_FALSE(setup.route.ellipses.empty());
  EXPECT_EQ(setup.route.waypoints.back(), Eigen::Vector2d(14.0, 3.0));
  ASSERT_TRUE(bool(setup.config.context_at));
  // The context sum is the offline map's, within R, with the paper's weights.
  for (const guidance::TurningPoint& t : setup.map->turns()) {
    EXPECT_GT(setup.config.context_at(t.position), 0.0);
  }
  EXPECT_FALSE(setup.world->IsFree(Eigen::Vector2d(-1.0, 3.0)));
  const TrialSetup plain =
      MakeTrialSetup(ParseScene(DepotScene("[14.0, 3.0]", "no-context"), "depot_scene.yaml"));
  EXPECT_FALSE(bool(plain.config.context_at));
  EXPECT_EQ(plain.config.context_sum, 0.0);
}

TEST(SceneMapWorld, BadMapScenesNameTheFileAndTheProblem) {
  try {
    ParseScene(
        "world: {map: no/such.yaml}\ngoal: [1, 1]\nstart: {human: [0, 0, 0], uav: [1, 0, 0]}\n",
        "s.yaml");
    FAIL() << "a missing map was accepted";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), ::testing::StartsWith("s.yaml:1: world.map: "));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no/such.yaml"));
  }
  // The committed simple map, with the goal 5 m west of it.
  try {
    ParseScene("world: {map: " + std::string(EVACSIM_SOURCE_DIR) +
                   "/scenes/maps/simple.yaml}\n"
                   "goal: [-5.0, 13.0]\n"
                   "start: {human: [1.5, 13.0, 0.0], uav: [3.0, 13.0, 0.0]}\n",
               "s.yaml");
    FAIL() << "a goal outside the map was accepted";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("outside the map"));
  }
}

}  // namespace
}  // namespace evacsim::engine

namespace evacsim::engine {
namespace {

TEST(SceneHandoff, MethodParsesAndTheHumanPathRunsFromTheHumanToTheExit) {
  const Scene scene = LoadScene(std::string(EVACSIM_SOURCE_DIR) + "/scenes/open_area.yaml");
  Scene handoff = scene;
  ASSERT_TRUE(ParseGuidanceMethod("hand-off", &handoff.guidance.method));
  EXPECT_STREQ(ToString(handoff.guidance.method), "hand-off");
  const TrialSetup setup = MakeTrialSetup(handoff);
  ASSERT_GE(setup.human_path.size(), 2u);
  EXPECT_EQ(setup.human_path.front(), scene.human_start.position);
  EXPECT_EQ(setup.human_path.back(), scene.goal);
  for (const Eigen::Vector2d& p : setup.human_path) EXPECT_TRUE(setup.world->IsFree(p));
  EXPECT_EQ(setup.config.context_sum, 0.0);  // no guide, no context
}

TEST(SceneHandoff, TheSceneCanNameTheMethod) {
  const Scene scene = ParseScene(
      "world: {ellipses: [{center: [0, 0], axes: [6, 3]}]}\n"
      "goal: [3, 0]\n"
      "start: {human: [-2, 0, 0], uav: [-0.5, 0, 0]}\n"
      "guidance: {method: hand-off, viewpoint_margin: 0.3}\n",
      "handoff.yaml");
  EXPECT_EQ(scene.guidance.method, GuidanceMethod::kHandoff);
  EXPECT_EQ(scene.guidance.viewpoint_margin_m, 0.3);
  EXPECT_EQ(MakeTrialSetup(scene).config.viewpoint_margin_m, 0.3);
}

}  // namespace
}  // namespace evacsim::engine
