// A scene file (YAML, DESIGN.md "Formats"): the world, the start poses, the
// exit and every parameter of the guide, the human and the simulation.
//
//   world:    {ellipses: [{center: [x, y], axes: [a, b], angle_deg: 0}, ...]}
//   goal:     [x, y]
//   start:    {human: [x, y, yaw], uav: [x, y, yaw]}      (yaw in radians)
//   guidance: {method: context|no-context|hand-off, viewpoint: ahead|heading,
//              solver: ipopt|structured, viewpoint_distance, viewpoint_margin, control_weight,
//              personal_space, personal_space_weight,
//              lookahead, beta, c, gamma, steps, horizon, v_max, omega_max,
//              a_max, alpha_max, context_sum}
//   human:    {model: cone, fov_deg, range, speed, stop_distance, scan_rate}
//   sim:      {dt, max_time, stall_time, seed}
//
// Only world, goal and start are required; every parameter defaults to
// guidance::NmpcParams, ConeHumanParams and TrialConfig. An unknown key, a
// wrong type, a value out of range, a start or goal outside the free space and
// an unreachable goal are errors: LoadScene throws SceneError with a one-line
// "FILE:LINE: problem" message.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/cone_human.h"
#include "engine/ellipse_world.h"
#include "engine/solver_kind.h"
#include "engine/trial.h"
#include "engine/world.h"
#include "guidance/ellipse.h"
#include "guidance/nmpc_params.h"
#include "guidance/offline_map.h"
#include "guidance/route_follower.h"

namespace evacsim::engine {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One free-space ellipse as written in the scene.
struct EllipseSpec {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d axes = Eigen::Vector2d::Ones();  // semi-axes (m) before the turn
  double angle_deg = 0.0;
  int line = 0;  // 1-based line in the scene file, 0 if not from a file
};

// The world's source: a union of ellipses, or a ROS map_server grid map
// (`map: PATH`, relative to the scene). Meshes (`mesh:`) come later.
enum class WorldKind { kEllipses, kMap };

struct SceneWorld {
  WorldKind kind = WorldKind::kEllipses;
  std::vector<EllipseSpec> ellipses;  // kEllipses: free space is their union
  std::string map;                    // kMap: the map YAML as written
  int map_line = 0;
};

enum class GuidanceMethod {
  kContext,    // C_context on: the sum of P_context of nearby turning points
  kNoContext,  // C_context off (context_sum forced to 0)
  kHandoff,    // no guide: the person follows checkpoints on the global path
};
const char* ToString(GuidanceMethod method);
// Accepts "context", "no-context" and "hand-off". Returns false on anything else.
bool ParseGuidanceMethod(const std::string& text, GuidanceMethod* method);

enum class HumanModel { kCone };
const char* ToString(HumanModel model);

struct SceneGuidance {
  GuidanceMethod method = GuidanceMethod::kContext;
  guidance::NmpcParams nmpc;
  double lookahead_m = TrialConfig{}.lookahead_m;
  double viewpoint_margin_m = TrialConfig{}.viewpoint_margin_m;
  bool viewpoint_ahead = TrialConfig{}.viewpoint_ahead;  // viewpoint: ahead (or heading)
  SolverKind solver = TrialConfig{}.solver;
  double context_sum = TrialConfig{}.context_sum;
};

struct SceneHuman {
  HumanModel model = HumanModel::kCone;
  ConeHumanParams cone;
};

struct SceneSim {
  double dt_s = TrialConfig{}.dt_s;
  double max_time_s = TrialConfig{}.max_time_s;
  double stall_time_s = TrialConfig{}.stall_time_s;
  std::uint64_t seed = TrialConfig{}.seed;
};

// 1-based lines of the scene's entries, for messages (0: not from a file).
struct SceneLines {
  int goal = 0;
  int human_start = 0;
  int uav_start = 0;
};

struct Scene {
  std::string file;                // as given to LoadScene; names the scene in messages
  std::filesystem::path base_dir;  // relative paths in the scene resolve against it
  SceneWorld world;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();  // the exit
  Pose2 human_start;
  Pose2 uav_start;  // the UAV starts at rest
  SceneGuidance guidance;
  SceneHuman human;
  SceneSim sim;
  SceneLines lines;

  // `path` resolved against base_dir (absolute paths are kept).
  std::filesystem::path Resolve(const std::filesystem::path& path) const;
};

struct WorldModel;

// Reads, parses and validates a scene, including MakeTrialSetup's checks.
// The world built for those checks goes to *model if given, so that a caller
// need not build the offline map (about a second) again. Throws SceneError.
Scene LoadScene(const std::filesystem::path& file, WorldModel* model = nullptr);
// The same from YAML text; `file` names it in messages and sets base_dir.
Scene ParseScene(const std::string& yaml, const std::filesystem::path& file,
                 WorldModel* model = nullptr);

// The part of a trial's set-up that does not depend on the starts: built once
// per scene and shared by every trial of a sweep (the offline map takes about
// a second to build).
struct WorldModel {
  std::shared_ptr<const World> world;
  std::shared_ptr<const guidance::OfflineMap> map;  // map worlds only
  // The person's free space as cells, for the geodesic and the pictures: the
  // map itself, or the ellipses rasterised at 5 cm.
  std::shared_ptr<const guidance::OccupancyGrid> grid;
  std::vector<guidance::Ellipse> ellipses;  // the free-space ellipses, either kind
};

// Builds the world of a scene. Throws SceneError naming the scene file when
// the map cannot be read or an ellipse is malformed.
WorldModel BuildWorldModel(const Scene& scene);

// What RunTrial takes.
struct TrialSetup : WorldModel {
  guidance::Route route;                    // the UAV's, from its start
  std::vector<Eigen::Vector2d> human_path;  // start.human, the waypoints, the exit
  TrialConfig config;
  double geodesic_m = 0.0;  // GridGeodesic from start.human to the exit
};

// The route from the UAV start to the goal, the person's path, the geodesic
// and the trial configuration, in `model` (BuildWorldModel of this scene's
// world). An ellipse world routes with BuildEllipseRoute; a map world routes
// over the offline map, and with the context method sums P_context within R
// of the UAV each step. Throws SceneError naming the scene file when a start
// or the goal is outside the free space or in an obstacle, the goal cannot be
// reached, or a parameter is invalid.
TrialSetup MakeTrialSetup(const Scene& scene, const WorldModel& model);
// Both steps.
TrialSetup MakeTrialSetup(const Scene& scene);

// The route through a union of ellipses from `start` to `goal`: the chain of
// fewest ellipses from one holding the start to one holding the goal, by
// breadth-first search over overlapping pairs (Gilitschenski-Hanebeck). Each
// waypoint is the deepest point of its ellipse and the next; the last is the
// goal.
// With start and goal in one ellipse the route is that ellipse alone. Returns
// false when the start or the goal is in no ellipse or no chain joins them.
bool BuildEllipseRoute(const std::vector<guidance::Ellipse>& ellipses, const Eigen::Vector2d& start,
                       const Eigen::Vector2d& goal, guidance::Route* route);

}  // namespace evacsim::engine
