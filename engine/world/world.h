// A 2D world a trial runs in: where the person can stand, what blocks sight,
// and where the UAV centre collides. The trial loop sees only this.
#pragma once

#include <Eigen/Core>

namespace evacsim::engine {

class World {
 public:
  virtual ~World() = default;
  // The person can stand here.
  virtual bool IsFree(const Eigen::Vector2d& p) const = 0;
  // Nothing between a and b blocks the view.
  virtual bool LineOfSight(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const = 0;
  // The UAV centre is in collision here: counted by the world, whatever the
  // planner believes.
  virtual bool UavCollides(const Eigen::Vector2d& p) const { return !IsFree(p); }
};

}  // namespace evacsim::engine
