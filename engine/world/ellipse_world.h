// A 2D world whose free space is a union of ellipses: the open area of the
// default scene and the bent corridor of the NMPC benchmark. Grid-map worlds
// come with the offline map.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/world/world.h"
#include "guidance/mapping/ellipse.h"

namespace evacsim::engine {

class EllipseWorld : public World {
 public:
  // Throws std::invalid_argument if there is no ellipse or one is malformed.
  explicit EllipseWorld(std::vector<guidance::Ellipse> free_space);

  bool IsFree(const Eigen::Vector2d& p) const override;
  // True when every point of the segment is free, checked every 5 cm.
  bool LineOfSight(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const override;
  const std::vector<guidance::Ellipse>& ellipses() const { return free_space_; }

 private:
  std::vector<guidance::Ellipse> free_space_;
};

}  // namespace evacsim::engine
