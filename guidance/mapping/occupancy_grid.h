// A 2D occupancy grid in the map frame: the planner's input, whether it was
// read from a ROS map_server map or flattened from a 3D mesh.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace evacsim::guidance {

struct OccupancyGrid {
  enum Cell : std::uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

  int width = 0;                                     // cells along x
  int height = 0;                                    // cells along y
  double resolution = 0.0;                           // metres per cell
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // map-frame position of cell (0, 0)'s corner
  // Row-major from the bottom: cells[y * width + x], y = 0 is the smallest y
  // (the last row of a map_server image, whose row 0 is the top).
  std::vector<std::uint8_t> cells;

  OccupancyGrid() = default;
  OccupancyGrid(int w, int h, double res, const Eigen::Vector2d& org, std::uint8_t fill = kFree)
      : width(w), height(h), resolution(res), origin(org), cells(std::size_t(w) * h, fill) {}

  bool InBounds(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  std::uint8_t at(int x, int y) const { return cells[std::size_t(y) * width + x]; }
  std::uint8_t& at(int x, int y) { return cells[std::size_t(y) * width + x]; }
  // Unknown space is an obstacle to the planner.
  bool Free(int x, int y) const { return InBounds(x, y) && at(x, y) == kFree; }

  Eigen::Vector2d CellCenter(int x, int y) const {
    return origin + resolution * Eigen::Vector2d(x + 0.5, y + 0.5);
  }
  // The cell holding p (may be out of bounds).
  Eigen::Vector2i CellOf(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d q = (p - origin) / resolution;
    return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
  }
  bool FreeAt(const Eigen::Vector2d& p) const {
    const Eigen::Vector2i c = CellOf(p);
    return Free(c.x(), c.y());
  }
};

}  // namespace evacsim::guidance
