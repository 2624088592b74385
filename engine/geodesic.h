// The walking distance a trial is measured against: the shortest path over a
// grid's free cells, the yardstick of tmt_ratio (TMT over the time to walk it).
#pragma once

#include <Eigen/Core>

#include "guidance/occupancy_grid.h"

namespace evacsim::engine {

// Dijkstra over the free cells, 8-connected (a diagonal step only where both
// cells beside it are free, so no corner is cut), from the cell holding
// `from` to the cell holding `to`, plus the straight pieces from `from` to its
// cell centre and from the last centre to `to`. Infinity when either end is
// not on a free cell or no path joins them. The 8-connected metric overstates
// a straight line at 22.5 degrees by up to 8 %.
double GridGeodesic(const guidance::OccupancyGrid& grid, const Eigen::Vector2d& from,
                    const Eigen::Vector2d& to);

}  // namespace evacsim::engine
