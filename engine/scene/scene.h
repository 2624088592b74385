// A scene file (YAML, DESIGN.md "Formats"): the world, the start poses, the
// exit and every parameter of the guide, the human and the simulation.
//
//   world:    {ellipses: [{center: [x, y], axes: [a, b], angle_deg: 0}, ...]}
//             or {map: PATH} or {mesh: {file, up, units_to_meters, cell, height_band,
//             bounds, missing_floor}, furniture: {count, zones, pathways, clear_width, blocks}}
//   messiness: zero|medium|high     (mesh worlds with furniture)
//   uav:      {height, radius}
//   render:   {width, height, perception: {width, height},
//              fpv|chase|side|top: {fov_deg, distance, height, near, far, cut}}
//   goal:     [x, y]
//   start:    {human: [x, y, yaw], uav: [x, y, yaw]}      (yaw in radians)
//   guidance: {method: context|no-context|hand-off, viewpoint: ahead|heading,
//              solver: ipopt|structured, viewpoint_distance, viewpoint_margin, control_weight,
//              personal_space, personal_space_weight,
//              lookahead, beta, c, gamma, steps, horizon, v_max, omega_max,
//              a_max, alpha_max, context_sum,
//              context_weights: w or [quarter, T, cross, other], context_radius}
//                                                           (map and mesh worlds)
//   human:    {model: cone|vision|keys, keys_file, fov_deg, range, speed, stop_distance,
//              scan_rate, turn_rate, perception_rate, eye_height}
//   sim:      {dt, max_time, stall_time, seed}
//   tracking: {rate, noise}     (absent: the guide and the log get the true poses)
//
// Only world, goal and start are required (only world, for SceneOptions::world_only); every
// parameter defaults to guidance::NmpcParams, ConeHumanParams and TrialConfig. An unknown key, a
// wrong type, a value out of range, a start or goal outside the free space and
// an unreachable goal are errors: LoadScene throws SceneError with a one-line
// "FILE:LINE: problem" message.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/common/pose2.h"
#include "engine/humans/cone_human.h"
#include "engine/render/render_settings.h"
#include "engine/sim/solver_kind.h"
#include "engine/sim/trial.h"
#include "engine/sim/trial_setup.h"
#include "engine/world/furniture_placement.h"
#include "engine/world/mesh_flattening.h"
#include "engine/world/up_axis.h"
#include "guidance/mapping/turning_points.h"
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

// The world's source: a union of ellipses, a ROS map_server grid map
// (`map: PATH`, relative to the scene), or a building mesh (`mesh:`).
enum class WorldKind { kEllipses, kMap, kMesh };

// A building mesh, flattened for the planner (DESIGN.md, "The 3D world").
struct SceneMesh {
  std::string file;  // as written, relative to the scene
  int line = 0;
  double units_to_meters = 1.0;  // times the file's own units
  std::optional<Axis> up;        // the up axis as written in the file; wins over its declaration
  double cell_m = 0.1;           // the flattened map's cell
  double band_low_m = 0.1;       // obstacles lie between these heights above the local floor
  std::optional<double> band_high_m;                 // unset: uav.height + uav.radius
  std::optional<Eigen::AlignedBox2d> bounds;         // unset: the building's extent
  MissingFloor missing_floor = MissingFloor::kAuto;  // auto | unknown | free
};

struct SceneWorld {
  WorldKind kind = WorldKind::kEllipses;
  std::vector<EllipseSpec> ellipses;  // kEllipses: free space is their union
  std::string map;                    // kMap: the map YAML as written
  int map_line = 0;
  SceneMesh mesh;             // kMesh
  FurnitureLayout furniture;  // kMesh: where messiness places furniture
  int furniture_line = 0;     // 0: the scene has no furniture block
};

// The UAV in a 3D world: a sphere at a fixed flight height. The radius also
// inflates the offline map's obstacles in every world.
struct SceneUav {
  double height_m = 1.8;  // above the floor; with the radius, under a 2.1 m door's lintel
  double radius_m = 0.25;
};

struct SceneGuidance {
  GuidanceMethod method = GuidanceMethod::kContext;
  guidance::NmpcParams nmpc;
  double lookahead_m = TrialConfig{}.lookahead_m;
  double viewpoint_margin_m = TrialConfig{}.viewpoint_margin_m;
  bool viewpoint_ahead = TrialConfig{}.viewpoint_ahead;  // viewpoint: ahead (or heading)
  SolverKind solver = TrialConfig{}.solver;
  double context_sum = TrialConfig{}.context_sum;
  // P_context of a quarter, T, cross and other turn (paper Eq. 5-6); one
  // number in the scene gives all four.
  std::array<double, 4> context_weights = {
      guidance::kContextWeights[0], guidance::kContextWeights[1], guidance::kContextWeights[2],
      guidance::kContextWeights[3]};
  // R: the turns within this distance of the UAV are summed (the paper gives none).
  double context_radius_m = guidance::kContextRadiusM;
};

struct SceneHuman {
  HumanModel model = HumanModel::kCone;
  ConeHumanParams cone;
  double eye_height_m = 1.6;  // 3D worlds: sight starts here above the floor
  double turn_rate_rps = KeyHumanParams{}.turn_rate_rps;     // the key-file human's
  double perception_hz = VisionHumanParams{}.perception_hz;  // the vision human's looks
  std::string keys_file;  // model keys: the key file, relative to the scene
  int keys_line = 0;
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
  Messiness messiness = Messiness::kZero;
  int messiness_line = 0;
  SceneUav uav;
  RenderSettings render;    // the rendered views (mesh worlds); eye_height from human.eye_height
  bool world_only = false;  // read with SceneOptions::world_only: no goal, start or trial
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();  // the exit
  Pose2 human_start;
  Pose2 uav_start;  // the UAV starts at rest
  SceneGuidance guidance;
  SceneHuman human;
  SceneSim sim;
  std::optional<PoseTrackingParams> tracking;  // the pose source; absent: exact poses
  SceneLines lines;

  // `path` resolved against base_dir (absolute paths are kept).
  std::filesystem::path Resolve(const std::filesystem::path& path) const;
};

struct WorldModel;

// What the command line changes in a scene before its world is built.
struct SceneOptions {
  std::optional<Messiness> messiness;  // wins over the scene's
  std::optional<std::uint64_t> seed;   // wins over sim.seed (the furniture is drawn from it)
  // Only the world is needed (evacsim map): goal and start may be absent, and
  // the trial checks are not made.
  bool world_only = false;
};

// Reads, parses and validates a scene, including MakeTrialSetup's checks.
// The world built for those checks goes to *model if given, so that a caller
// need not build the offline map (about a second) again. Throws SceneError.
Scene LoadScene(const std::filesystem::path& file, WorldModel* model = nullptr,
                const SceneOptions& options = {});
// The same from YAML text; `file` names it in messages and sets base_dir.
Scene ParseScene(const std::string& yaml, const std::filesystem::path& file,
                 WorldModel* model = nullptr, const SceneOptions& options = {});

}  // namespace evacsim::engine
