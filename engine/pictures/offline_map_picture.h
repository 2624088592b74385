// An offline map as the content of a map picture: its ellipses, route graph,
// turning points and inflated obstacles.
#pragma once

#include "engine/pictures/map_picture.h"
#include "guidance/mapping/occupancy_grid.h"
#include "guidance/mapping/offline_map.h"

namespace evacsim::engine {

// Everything of the map for DrawMapPicture; `inflated` must outlive the result.
MapPictureContent MapContent(const guidance::OfflineMap& map,
                             const guidance::OccupancyGrid& inflated);
// The blocked cells (inflated obstacles and unknown) as an occupancy grid.
guidance::OccupancyGrid InflatedGrid(const guidance::OfflineMap& map);

}  // namespace evacsim::engine
