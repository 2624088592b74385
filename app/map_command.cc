// evacsim map: the offline map of a map_server map, or of a scene's world
// (a mesh flattened for the planner), to files and a picture.
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/scene_options.h"
#include "engine/common/atomic_file.h"
#include "engine/common/read_file.h"
#include "engine/maps/map_server.h"
#include "engine/maps/offline_map_json.h"
#include "engine/pictures/canvas.h"
#include "engine/pictures/offline_map_picture.h"
#include "engine/scene/scene.h"
#include "guidance/mapping/offline_map.h"

namespace evacsim::app {
namespace {

namespace fs = std::filesystem;

struct MapOptions {
  std::string input;
  std::string out = "out/map";
  double radius = guidance::OfflineMapParams{}.uav_radius_m;
  std::string messiness;
  std::vector<double> start, goal;
  const CLI::Option* radius_option = nullptr;
};

// A scene has a top-level `world`; a map_server map has `image` instead.
bool IsScene(const std::string& path) {
  try {
    const YAML::Node root = YAML::Load(engine::ReadFile(path, "map"));
    return root.IsMap() && root["world"];
  } catch (const std::exception&) {
    return false;  // the map reader reports what is wrong with it
  }
}

// The offline map of a map_server map, built here with --radius.
std::shared_ptr<const guidance::OfflineMap> MapOfMapFile(const MapOptions& o) {
  const guidance::OccupancyGrid grid = engine::LoadMapServerMap(o.input);
  guidance::OfflineMapParams params;
  params.uav_radius_m = o.radius;
  try {
    return std::make_shared<guidance::OfflineMap>(grid, params);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(o.input + ": " + e.what());
  }
}

// The offline map of a scene's world: a map or a mesh (only the world block
// is needed). The scene's uav.radius inflates it.
std::shared_ptr<const guidance::OfflineMap> MapOfScene(const MapOptions& o,
                                                       nlohmann::ordered_json* summary) {
  if (o.radius_option->count() > 0) {
    throw std::runtime_error(o.input +
                             ": --radius is for map_server maps; a scene sets uav.radius");
  }
  engine::SceneOptions options;
  options.world_only = true;
  options.messiness = MessinessOption(o.messiness);
  engine::WorldModel model;
  const engine::Scene scene = engine::LoadScene(o.input, &model, options);
  PrintWarnings(model);
  if (!model.map) {
    throw std::runtime_error(o.input + ": an ellipse world has no offline map (use a map or mesh)");
  }
  if (model.mesh) {
    (*summary)["triangles"] = model.mesh->triangles.size();
    (*summary)["messiness"] = engine::ToString(scene.messiness);
    (*summary)["furniture"] = model.furniture.size();
    (*summary)["blocked_pathways"] = model.blocked_pathways;
  }
  return model.map;
}

void RunMap(const MapOptions& o) {
  nlohmann::ordered_json summary;
  summary["map"] = o.input;
  const auto t0 = std::chrono::steady_clock::now();
  const bool scene = IsScene(o.input);
  if (!scene && !o.messiness.empty()) {
    throw std::runtime_error(o.input + ": --messiness needs a scene with a mesh world");
  }
  const std::shared_ptr<const guidance::OfflineMap> map =
      scene ? MapOfScene(o, &summary) : MapOfMapFile(o);
  const guidance::OccupancyGrid& grid = map->grid();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Everything is computed and checked before the first file is written.
  std::unique_ptr<guidance::RouteQuery> route;
  if (!o.start.empty()) {  // CLI11 makes --start and --goal come together, each as X Y
    route = std::make_unique<guidance::RouteQuery>(
        map->Query({o.start[0], o.start[1]}, {o.goal[0], o.goal[1]}));
    if (route->status != guidance::RouteStatus::kOk) {
      throw std::runtime_error(o.input + ": " + route->message);
    }
  }
  const guidance::OccupancyGrid inflated = engine::InflatedGrid(*map);
  engine::MapPictureContent content = engine::MapContent(*map, inflated);
  if (route) {
    content.route.push_back({o.start[0], o.start[1]});
    for (const Eigen::Vector2d& w : route->route.waypoints) content.route.push_back(w);
    content.start = Eigen::Vector2d(o.start[0], o.start[1]);
    content.goal = Eigen::Vector2d(o.goal[0], o.goal[1]);
  }
  const std::string png = engine::EncodePng(engine::DrawMapPicture(grid, content));

  const fs::path dir = o.out;
  engine::EnsureWritableDirectory(dir);
  engine::WriteFileAtomically(dir / "ellipses.json", engine::EllipsesJson(*map).dump(1) + "\n");
  engine::WriteFileAtomically(dir / "graph.json",
                              engine::GraphJson(*map, route.get()).dump(1) + "\n");
  engine::WriteFileAtomically(dir / "turns.json", engine::TurnsJson(*map).dump(1) + "\n");
  engine::WriteFileAtomically(dir / "map.png", png);

  summary["ellipses"] = map->ellipses().size();
  summary["coverage"] = map->coverage();
  summary["components"] = map->components();
  summary["turns"] = engine::TurnCounts(*map);
  summary["nodes"] = map->nodes().size();
  summary["edges"] = map->edges().size();
  if (route) summary["route_length_m"] = route->length_m;
  summary["seconds"] = seconds;
  std::cerr << "wrote " << (dir / "ellipses.json").string()
            << ", graph.json, turns.json, map.png\n";
  std::cout << summary.dump() << std::endl;
}

}  // namespace

void AddMapCommand(CLI::App& app) {
  static MapOptions o;
  CLI::App* cmd = app.add_subcommand(
      "map", "Offline map of a map_server map or a scene's world: ellipses, route graph, turns");
  cmd->add_option("input", o.input, "Map YAML (map_server format), or a scene (YAML with world:)")
      ->required();
  cmd->add_option("--out", o.out, "Output folder")->capture_default_str();
  o.radius_option =
      cmd->add_option("--radius", o.radius,
                      "UAV radius (m) for a map_server map: obstacles are inflated by it")
          ->capture_default_str();
  AddMessinessOption(cmd, &o.messiness);
  CLI::Option* start =
      cmd->add_option("--start", o.start, "Also plan a route from X Y")->expected(2);
  CLI::Option* goal = cmd->add_option("--goal", o.goal, "... to X Y")->expected(2);
  start->needs(goal);
  goal->needs(start);
  cmd->callback([] { RunMap(o); });
}

}  // namespace evacsim::app
