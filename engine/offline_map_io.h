// The files `evacsim map` writes for an offline map: ellipses.json,
// graph.json, turns.json and the picture's content.
#pragma once

#include <nlohmann/json.hpp>

#include "engine/map_picture.h"
#include "guidance/offline_map.h"

namespace evacsim::engine {

// {"frame": "map", "ellipses": [{"center": [x, y], "shape": [[a, b], [b, c]]}, ...]}
nlohmann::ordered_json EllipsesJson(const guidance::OfflineMap& map);
// {"frame": "map", "nodes": [{"position", "ellipses": [i, j], "depth"}], "edges":
// [{"from", "to", "ellipse", "length"}], and with a route, "route": {"length",
// "legs": [{"ellipse": {...}, "waypoint": [x, y]}]}}
nlohmann::ordered_json GraphJson(const guidance::OfflineMap& map,
                                 const guidance::RouteQuery* route = nullptr);
// {"frame": "map", "turns": [{"position": [x, y], "type": "quarter|T|cross|other"}]}
nlohmann::ordered_json TurnsJson(const guidance::OfflineMap& map);
// Counts per turn type, all four keys present.
nlohmann::ordered_json TurnCounts(const guidance::OfflineMap& map);

// Everything of the map for DrawMapPicture; `inflated` must outlive the result.
MapPictureContent MapContent(const guidance::OfflineMap& map,
                             const guidance::OccupancyGrid& inflated);
// The blocked cells (inflated obstacles and unknown) as an occupancy grid.
guidance::OccupancyGrid InflatedGrid(const guidance::OfflineMap& map);

}  // namespace evacsim::engine
