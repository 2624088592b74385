// Covers the free space of an (inflated) occupancy grid with obstacle-free
// ellipses grown on its distance transform.
//
// Why this method: IRIS needs a semidefinite program per ellipse, and we have
// neither an SDP solver in Debian's set nor the time budget (2 s per map).
// Growing on the distance transform is exact about the one invariant that
// matters (no part of a blocked cell inside), deterministic, and fast: each
// seed is the uncovered cell of largest clearance r, and the ellipse centred
// there is the one of largest area over 16 headings and 5 minor axes b below
// r, whose major axis is the largest that keeps every corner of a blocked
// cell, and the outside of the map, outside. In
// corridors this gives long ellipses along the corridor; in rooms, discs
// with elongated ellipses filling the corners.
#pragma once

#include <vector>

#include "guidance/mapping/ellipse.h"
#include "guidance/mapping/occupancy_grid.h"

namespace evacsim::guidance {

struct CoverParams {
  double max_semi_axis_m = 8.0;           // keeps ellipses local (and the scans cheap)
  double coverage_goal = 0.995;           // stop once this fraction of free cells is covered
  double min_seed_clearance_cells = 1.5;  // thinner slivers along walls are left
};

struct Cover {
  std::vector<Ellipse> ellipses;
  std::vector<int> owner;  // per cell: the first ellipse containing its centre, or -1
  double coverage = 0.0;   // covered fraction of the free cells
};

// `blocked` is true for every cell the UAV centre must not enter (inflated
// obstacles and unknown space). The result is deterministic.
Cover CoverFreeSpace(const OccupancyGrid& grid, const std::vector<bool>& blocked,
                     const std::vector<double>& clearance_cells, const CoverParams& params);

}  // namespace evacsim::guidance
