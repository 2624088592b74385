// The 2D world of a grid map: the person stands on free cells, occupied and
// unknown cells block sight (a ray cast through the grid), and the UAV
// collides wherever the planner's inflated map is blocked.
#pragma once

#include <vector>

#include "engine/world/world.h"
#include "guidance/mapping/occupancy_grid.h"

namespace evacsim::engine {

class GridWorld : public World {
 public:
  // uav_blocked: per cell, true where the UAV centre collides (the obstacles
  // inflated by the UAV radius, as guidance::OfflineMap::blocked()).
  GridWorld(guidance::OccupancyGrid grid, std::vector<bool> uav_blocked);

  bool IsFree(const Eigen::Vector2d& p) const override { return grid_.FreeAt(p); }
  // Amanatides-Woo traversal of every cell the segment touches.
  bool LineOfSight(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const override;
  bool UavCollides(const Eigen::Vector2d& p) const override;
  const guidance::OccupancyGrid& grid() const { return grid_; }

 private:
  guidance::OccupancyGrid grid_;
  std::vector<bool> uav_blocked_;
};

}  // namespace evacsim::engine
