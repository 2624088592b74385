// Test maps drawn as boxes: the cells of a grid whose centres lie in
// [x0, x1) x [y0, y1), in metres, set to one value.
#pragma once

#include <cstdint>

#include "guidance/mapping/occupancy_grid.h"

namespace evacsim::testing {

inline void FillBox(guidance::OccupancyGrid& g, double x0, double y0, double x1, double y1,
                    std::uint8_t value) {
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Eigen::Vector2d c = g.CellCenter(x, y);
      if (c.x() >= x0 && c.x() < x1 && c.y() >= y0 && c.y() < y1) g.at(x, y) = value;
    }
  }
}

}  // namespace evacsim::testing
