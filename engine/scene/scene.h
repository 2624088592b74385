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
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/common/pose2.h"
#include "engine/humans/cone_human.h"
#include "engine/sim/solver_kind.h"
#include "engine/sim/trial.h"
#include "engine/sim/trial_setup.h"
#include "guidance/nmpc/nmpc_params.h"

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

}  // namespace evacsim::engine
