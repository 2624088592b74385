#include "engine/maps/offline_map_json.h"

namespace evacsim::engine {

using nlohmann::ordered_json;

namespace {

ordered_json Point(const Eigen::Vector2d& p) {
  return {p.x(), p.y()};
}

ordered_json EllipseJson(const guidance::Ellipse& e) {
  ordered_json j;
  j["center"] = Point(e.center);
  j["shape"] = {{e.shape(0, 0), e.shape(0, 1)}, {e.shape(1, 0), e.shape(1, 1)}};
  return j;
}

}  // namespace

ordered_json EllipsesJson(const guidance::OfflineMap& map) {
  ordered_json j;
  j["frame"] = "map";
  j["ellipses"] = ordered_json::array();
  for (const guidance::Ellipse& e : map.ellipses()) j["ellipses"].push_back(EllipseJson(e));
  return j;
}

ordered_json GraphJson(const guidance::OfflineMap& map, const guidance::RouteQuery* route) {
  ordered_json j;
  j["frame"] = "map";
  j["nodes"] = ordered_json::array();
  for (const guidance::RouteNode& n : map.nodes()) {
    j["nodes"].push_back({{"position", Point(n.position)},
                          {"ellipses", {n.ellipse_a, n.ellipse_b}},
                          {"depth", n.depth}});
  }
  j["edges"] = ordered_json::array();
  for (const guidance::RouteEdge& e : map.edges()) {
    j["edges"].push_back({{"from", e.from},
                          {"to", e.to},
                          {"ellipse", e.ellipse},
                          {"length", e.length},
                          {"cost", e.cost}});
  }
  if (route != nullptr) {
    ordered_json legs = ordered_json::array();
    for (size_t i = 0; i < route->route.ellipses.size(); ++i) {
      legs.push_back({{"ellipse", EllipseJson(route->route.ellipses[i])},
                      {"waypoint", Point(route->route.waypoints[i])}});
    }
    j["route"] = {{"length", route->length_m}, {"legs", legs}};
  }
  return j;
}

ordered_json TurnsJson(const guidance::OfflineMap& map) {
  ordered_json j;
  j["frame"] = "map";
  j["turns"] = ordered_json::array();
  for (const guidance::TurningPoint& t : map.turns()) {
    j["turns"].push_back({{"position", Point(t.position)}, {"type", guidance::ToString(t.type)}});
  }
  return j;
}

ordered_json TurnCounts(const guidance::OfflineMap& map) {
  ordered_json j = {{"quarter", 0}, {"T", 0}, {"cross", 0}, {"other", 0}};
  for (const guidance::TurningPoint& t : map.turns()) {
    j[guidance::ToString(t.type)] = j[guidance::ToString(t.type)].get<int>() + 1;
  }
  return j;
}

}  // namespace evacsim::engine
