#include "engine/pictures/offline_map_picture.h"

namespace evacsim::engine {

guidance::OccupancyGrid InflatedGrid(const guidance::OfflineMap& map) {
  guidance::OccupancyGrid g = map.grid();
  for (size_t i = 0; i < g.cells.size(); ++i) {
    g.cells[i] =
        map.blocked()[i] ? guidance::OccupancyGrid::kOccupied : guidance::OccupancyGrid::kFree;
  }
  return g;
}

MapPictureContent MapContent(const guidance::OfflineMap& map,
                             const guidance::OccupancyGrid& inflated) {
  MapPictureContent c;
  c.ellipses = map.ellipses();
  for (const guidance::RouteNode& n : map.nodes()) c.nodes.push_back(n.position);
  for (const guidance::RouteEdge& e : map.edges()) c.edges.push_back({e.from, e.to});
  for (const guidance::TurningPoint& t : map.turns()) {
    c.turns.push_back({t.position, guidance::ToString(t.type)});
  }
  c.inflated = &inflated;
  return c;
}

}  // namespace evacsim::engine
