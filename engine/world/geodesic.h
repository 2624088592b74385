// The walking distance a trial is measured against: the shortest path over a
// grid's free cells, the yardstick of tmt_ratio (TMT over the time to walk it).
#pragma once

#include <Eigen/Core>

#include "guidance/mapping/occupancy_grid.h"

namespace evacsim::engine {

// Dijkstra over the free cells, 8-connected (a diagonal step only where both
// cells beside it are free, so no corner is cut), from the cell holding
// `from` to the cell holding `to`; the path of cell centres, with `from` and
// `to` as its ends, is then pulled taut through straight sight over free
// cells, so that it is within about a cell of the true shortest path.
// Infinity when either end is not on a free cell or no path joins them.
double GridGeodesic(const guidance::OccupancyGrid& grid, const Eigen::Vector2d& from,
                    const Eigen::Vector2d& to);

}  // namespace evacsim::engine
