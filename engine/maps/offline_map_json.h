// The JSON files `evacsim map` writes for an offline map: ellipses.json,
// graph.json and turns.json.
#pragma once

#include <nlohmann/json.hpp>

#include "guidance/mapping/offline_map.h"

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

}  // namespace evacsim::engine
