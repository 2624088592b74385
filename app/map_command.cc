// evacsim map: the offline map of a map_server map, to files and a picture.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/commands.h"
#include "engine/common/atomic_file.h"
#include "engine/maps/map_server.h"
#include "engine/maps/offline_map_json.h"
#include "engine/pictures/canvas.h"
#include "engine/pictures/offline_map_picture.h"
#include "guidance/mapping/offline_map.h"

namespace evacsim::app {
namespace {

namespace fs = std::filesystem;

struct MapOptions {
  std::string input;
  std::string out = "out/map";
  double radius = guidance::OfflineMapParams{}.uav_radius_m;
  std::vector<double> start, goal;
};

void RunMap(const MapOptions& o) {
  const guidance::OccupancyGrid grid = engine::LoadMapServerMap(o.input);
  guidance::OfflineMapParams params;
  params.uav_radius_m = o.radius;
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<guidance::OfflineMap> map;
  try {
    map = std::make_unique<guidance::OfflineMap>(grid, params);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(o.input + ": " + e.what());
  }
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

  nlohmann::ordered_json summary;
  summary["map"] = o.input;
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
      "map", "Offline map of a ROS map_server map: ellipses, route graph, turns");
  cmd->add_option("input", o.input, "Map YAML (map_server format)")->required();
  cmd->add_option("--out", o.out, "Output folder")->capture_default_str();
  cmd->add_option("--radius", o.radius, "UAV radius (m): obstacles are inflated by it")
      ->capture_default_str();
  CLI::Option* start =
      cmd->add_option("--start", o.start, "Also plan a route from X Y")->expected(2);
  CLI::Option* goal = cmd->add_option("--goal", o.goal, "... to X Y")->expected(2);
  start->needs(goal);
  goal->needs(start);
  cmd->callback([] { RunMap(o); });
}

}  // namespace evacsim::app
