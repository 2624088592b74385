// Small synthetic grids shared by the offline-map tests: 3 m corridors at
// 0.1 m in solid rock.
#pragma once

#include <cmath>
#include <cstdint>

#include "guidance/mapping/occupancy_grid.h"

namespace evacsim::guidance::test_support {

inline OccupancyGrid Solid(double w_m, double h_m, double res = 0.1) {
  return OccupancyGrid(int(std::lround(w_m / res)), int(std::lround(h_m / res)), res,
                       Eigen::Vector2d::Zero(), OccupancyGrid::kOccupied);
}

// Sets the cells whose centres are in [x0, x1) x [y0, y1).
inline void Fill(OccupancyGrid* g, double x0, double y0, double x1, double y1,
                 std::uint8_t value = OccupancyGrid::kFree) {
  for (int y = 0; y < g->height; ++y) {
    for (int x = 0; x < g->width; ++x) {
      const Eigen::Vector2d c = g->CellCenter(x, y);
      if (c.x() >= x0 && c.x() < x1 && c.y() >= y0 && c.y() < y1) g->at(x, y) = value;
    }
  }
}

inline OccupancyGrid LCorridor() {  // centre lines meet at (18.5, 3.5)
  OccupancyGrid g = Solid(24.0, 24.0);
  Fill(&g, 2.0, 2.0, 20.0, 5.0);
  Fill(&g, 17.0, 2.0, 20.0, 22.0);
  return g;
}

inline OccupancyGrid TJunction() {  // at (15, 3.5)
  OccupancyGrid g = Solid(30.0, 20.0);
  Fill(&g, 2.0, 2.0, 28.0, 5.0);
  Fill(&g, 13.5, 5.0, 16.5, 18.0);
  return g;
}

inline OccupancyGrid Crossing() {  // at (15, 15)
  OccupancyGrid g = Solid(30.0, 30.0);
  Fill(&g, 2.0, 13.5, 28.0, 16.5);
  Fill(&g, 13.5, 2.0, 16.5, 28.0);
  return g;
}

}  // namespace evacsim::guidance::test_support
