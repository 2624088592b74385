#include "engine/scene/trial_builder.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>

#include "engine/common/pose2.h"
#include "engine/maps/map_server.h"
#include "engine/scene/mesh_world_builder.h"
#include "engine/world/ellipse_world.h"
#include "engine/world/geodesic.h"
#include "engine/world/grid_world.h"
#include "guidance/mapping/ellipse_route.h"

namespace evacsim::engine {

namespace {

std::string Format(const Eigen::Vector2d& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%g, %g)", p.x(), p.y());
  return buf;
}

// Builds a SceneError "FILE[:LINE]: problem" for the scene.
using Fail = std::function<SceneError(int line, const std::string& problem)>;
Fail SceneFail(const Scene& scene) {
  const std::string file = scene.file.empty() ? std::string("scene") : scene.file;
  return [file](int line, const std::string& problem) {
    return SceneError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                      problem);
  };
}

// The ellipses' union as cells of `resolution`, over their bounding box.
guidance::OccupancyGrid RasterizeEllipses(const EllipseWorld& world, double resolution) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const guidance::Ellipse& e : world.ellipses()) {
    // The half extents of {d : d' S d <= 1} along x and y: sqrt(diag(S^-1)).
    const Eigen::Vector2d half = e.shape.inverse().diagonal().cwiseSqrt();
    lo = lo.cwiseMin(e.center - half);
    hi = hi.cwiseMax(e.center + half);
  }
  lo.array() -= resolution;
  hi.array() += resolution;
  const Eigen::Vector2i size = ((hi - lo) / resolution).array().ceil().cast<int>();
  guidance::OccupancyGrid grid(size.x(), size.y(), resolution, lo,
                               guidance::OccupancyGrid::kOccupied);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      if (world.IsFree(grid.CellCenter(x, y))) grid.at(x, y) = guidance::OccupancyGrid::kFree;
    }
  }
  return grid;
}

}  // namespace

WorldModel BuildWorldModel(const Scene& scene) {
  const Fail fail = SceneFail(scene);
  WorldModel model;
  if (scene.world.kind == WorldKind::kMesh) return BuildMeshWorldModel(scene);
  if (scene.world.kind == WorldKind::kMap) {
    std::shared_ptr<guidance::OfflineMap> map;
    guidance::OfflineMapParams params;
    params.uav_radius_m = scene.uav.radius_m;
    try {
      map = std::make_shared<guidance::OfflineMap>(LoadMapServerMap(scene.Resolve(scene.world.map)),
                                                   params);
    } catch (const std::exception& e) {  // MapError names the map file
      throw fail(scene.world.map_line, "world.map: " + std::string(e.what()));
    }
    model.world = std::make_shared<GridWorld>(map->grid(), map->blocked());
    model.grid = std::shared_ptr<const guidance::OccupancyGrid>(map, &map->grid());
    model.ellipses = map->ellipses();
    model.map = std::move(map);
    return model;
  }
  for (size_t i = 0; i < scene.world.ellipses.size(); ++i) {
    const EllipseSpec& s = scene.world.ellipses[i];
    try {
      model.ellipses.push_back(
          guidance::EllipseFromAxes(s.center, s.axes.x(), s.axes.y(), DegToRad(s.angle_deg)));
    } catch (const std::invalid_argument& e) {
      throw fail(s.line, "world.ellipses[" + std::to_string(i) + "]: " + e.what());
    }
  }
  if (model.ellipses.empty()) throw fail(0, "the world has no free-space ellipse");
  const auto world = std::make_shared<EllipseWorld>(model.ellipses);
  model.grid = std::make_shared<guidance::OccupancyGrid>(RasterizeEllipses(*world, 0.05));
  model.world = world;
  return model;
}

namespace {

// The trial's configuration and method from the scene's parameters.
void ConfigureTrial(const Scene& scene, const Fail& fail, TrialSetup* setup) {
  TrialConfig& config = setup->config;
  config.nmpc = scene.guidance.nmpc;
  config.lookahead_m = scene.guidance.lookahead_m;
  config.viewpoint_margin_m = scene.guidance.viewpoint_margin_m;
  config.viewpoint_ahead = scene.guidance.viewpoint_ahead;
  config.solver = scene.guidance.solver;
  config.context_sum =
      scene.guidance.method == GuidanceMethod::kContext ? scene.guidance.context_sum : 0.0;
  config.human = scene.human.cone;
  config.human_start = scene.human_start;
  config.uav_start << scene.uav_start.position, scene.uav_start.yaw, 0.0, 0.0;
  config.exit = scene.goal;
  config.dt_s = scene.sim.dt_s;
  config.max_time_s = scene.sim.max_time_s;
  config.stall_time_s = scene.sim.stall_time_s;
  config.seed = scene.sim.seed;
  config.tracking = scene.tracking;
  setup->method = scene.guidance.method;
  setup->handoff.speed_mps = scene.human.cone.speed_mps;
  setup->handoff.dt_s = config.dt_s;
  setup->handoff.max_time_s = config.max_time_s;
  setup->handoff.exit_radius_m = config.exit_radius_m;
  setup->handoff.seed = scene.sim.seed;
  try {
    config.Validate();
  } catch (const std::invalid_argument& e) {
    throw fail(0, e.what());
  }
}

// Who is guided: the scene's human model, its parameters, its key file.
void ConfigurePerson(const Scene& scene, const WorldModel& model, const Fail& fail,
                     TrialSetup* setup) {
  const SceneHuman& h = scene.human;
  PersonSetup& person = setup->person;
  person.model = h.model;
  person.vision.speed_mps = h.cone.speed_mps;
  person.vision.stop_distance_m = h.cone.stop_distance_m;
  person.vision.scan_rate_rps = h.cone.scan_rate_rps;
  person.vision.perception_hz = h.perception_hz;
  person.keys.speed_mps = h.cone.speed_mps;
  person.keys.turn_rate_rps = h.turn_rate_rps;
  if (h.model == HumanModel::kVision && !model.mesh) {
    throw fail(0,
               "human.model vision looks at a rendered view: it needs a mesh world "
               "(world.mesh)");
  }
  if (h.model != HumanModel::kKeys) return;
  if (h.keys_file.empty()) {
    throw fail(0, "human.model keys needs human.keys_file (the key file to replay)");
  }
  try {
    person.key_script = ReadKeyScript(scene.Resolve(h.keys_file));
  } catch (const std::runtime_error& e) {
    throw SceneError(e.what());  // the key file's own "FILE:LINE: problem"
  }
}

// The UAV's route and the person's waypoints over the offline map; with the
// context method, the context sum of the map's turning points.
void RouteOverMap(const Scene& scene, const std::shared_ptr<const guidance::OfflineMap>& map,
                  const Fail& fail, TrialSetup* setup, std::vector<Eigen::Vector2d>* from_human) {
  const auto route_from = [&](const Eigen::Vector2d& start, int start_line, const char* who) {
    guidance::RouteQuery q = map->Query(start, scene.goal);
    if (q.status != guidance::RouteStatus::kOk) {
      // An unreachable goal names the goal's line, as in an ellipse world.
      const bool goal_bad = q.status == guidance::RouteStatus::kGoalBlocked ||
                            q.status == guidance::RouteStatus::kGoalOutsideMap ||
                            q.status == guidance::RouteStatus::kUnreachable;
      throw fail(goal_bad ? scene.lines.goal : start_line, std::string(who) + ": " + q.message);
    }
    return q.route;
  };
  setup->route = route_from(scene.uav_start.position, scene.lines.uav_start, "start.uav");
  // The NMPC keeps the UAV inside the route's ellipses from the first step,
  // so a start in the few percent of free space the cover leaves out (thin
  // gaps along walls) has no feasible plan at all.
  if (!setup->route.ellipses.front().Contains(scene.uav_start.position)) {
    throw fail(scene.lines.uav_start,
               "start.uav " + Format(scene.uav_start.position) +
                   " is in no free-space ellipse of the offline map (too near an obstacle "
                   "for the planner; move it toward the middle of the free space)");
  }
  *from_human =
      route_from(scene.human_start.position, scene.lines.human_start, "start.human").waypoints;
  if (scene.guidance.method == GuidanceMethod::kContext) {
    double weights[4];
    std::copy(scene.guidance.context_weights.begin(), scene.guidance.context_weights.end(),
              weights);
    const double radius = scene.guidance.context_radius_m;
    setup->config.context_at = [map, weights, radius](const Eigen::Vector2d& p) {
      return map->ContextSum(p, radius, weights);
    };
  }
}

// The same through the world's own ellipses, with the starts and the goal
// checked to be in free space.
void RouteOverEllipses(const Scene& scene, const WorldModel& model, const Fail& fail,
                       TrialSetup* setup, std::vector<Eigen::Vector2d>* from_human) {
  const auto require_free = [&](const Eigen::Vector2d& p, const char* name, int line) {
    if (!model.world->IsFree(p)) {
      throw fail(line, std::string(name) + " " + Format(p) +
                           " is outside the free space (in no world ellipse)");
    }
  };
  require_free(scene.uav_start.position, "start.uav", scene.lines.uav_start);
  require_free(scene.human_start.position, "start.human", scene.lines.human_start);
  require_free(scene.goal, "goal", scene.lines.goal);
  const auto route_from = [&](const Eigen::Vector2d& start, const char* who) {
    guidance::Route route;
    if (!guidance::BuildEllipseRoute(model.ellipses, start, scene.goal, &route)) {
      throw fail(scene.lines.goal, "goal " + Format(scene.goal) + " cannot be reached from " + who +
                                       ": no chain of overlapping world ellipses joins them");
    }
    return route;
  };
  setup->route = route_from(scene.uav_start.position, "start.uav");
  *from_human = route_from(scene.human_start.position, "start.human").waypoints;
}

}  // namespace

TrialSetup MakeTrialSetup(const Scene& scene, const WorldModel& model) {
  const Fail fail = SceneFail(scene);
  TrialSetup setup;
  static_cast<WorldModel&>(setup) = model;
  ConfigureTrial(scene, fail, &setup);
  ConfigurePerson(scene, model, fail, &setup);
  std::vector<Eigen::Vector2d> from_human;
  if (model.map) {
    RouteOverMap(scene, model.map, fail, &setup, &from_human);
  } else {
    RouteOverEllipses(scene, model, fail, &setup, &from_human);
  }
  setup.human_path = {scene.human_start.position};
  setup.human_path.insert(setup.human_path.end(), from_human.begin(), from_human.end());
  setup.geodesic_m = GridGeodesic(*model.grid, scene.human_start.position, scene.goal);
  return setup;
}

TrialSetup MakeTrialSetup(const Scene& scene) {
  return MakeTrialSetup(scene, BuildWorldModel(scene));
}

}  // namespace evacsim::engine
