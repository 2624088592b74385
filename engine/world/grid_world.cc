#include "engine/world/grid_world.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace evacsim::engine {

GridWorld::GridWorld(guidance::OccupancyGrid grid, std::vector<bool> uav_blocked)
    : grid_(std::move(grid)), uav_blocked_(std::move(uav_blocked)) {
  if (uav_blocked_.size() != grid_.cells.size()) {
    throw std::invalid_argument("grid world: the UAV mask does not match the grid");
  }
}

bool GridWorld::UavCollides(const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = grid_.CellOf(p);
  return !grid_.InBounds(c.x(), c.y()) || uav_blocked_[size_t(c.y()) * grid_.width + c.x()];
}

bool GridWorld::LineOfSight(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const Eigen::Vector2d p = (a - grid_.origin) / grid_.resolution;
  const Eigen::Vector2d q = (b - grid_.origin) / grid_.resolution;
  const Eigen::Vector2d d = q - p;
  int x = int(std::floor(p.x())), y = int(std::floor(p.y()));
  const int xe = int(std::floor(q.x())), ye = int(std::floor(q.y()));
  const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Parameter t along the segment at which the ray crosses the next cell
  // border in x and in y, and the step between borders.
  const double dtx = d.x() != 0 ? std::abs(1.0 / d.x()) : kInf;
  const double dty = d.y() != 0 ? std::abs(1.0 / d.y()) : kInf;
  double tx = d.x() != 0
                  ? (sx > 0 ? std::floor(p.x()) + 1 - p.x() : p.x() - std::floor(p.x())) * dtx
                  : kInf;
  double ty = d.y() != 0
                  ? (sy > 0 ? std::floor(p.y()) + 1 - p.y() : p.y() - std::floor(p.y())) * dty
                  : kInf;
  const int max_steps = std::abs(xe - x) + std::abs(ye - y) + 1;
  for (int i = 0; i < max_steps; ++i) {
    if (!grid_.Free(x, y)) return false;
    if (x == xe && y == ye) return true;
    if (tx < ty) {
      tx += dtx;
      x += sx;
    } else {
      ty += dty;
      y += sy;
    }
  }
  return grid_.Free(xe, ye);
}

}  // namespace evacsim::engine
