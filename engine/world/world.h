// The world a trial runs in, seen in the plane: where the person can stand
// and walk, what blocks sight, and where the UAV collides. The trial loop sees
// only this. A 3D world (MeshWorld) answers at the person's eye height and
// the UAV's flight height.
#pragma once

#include <Eigen/Core>

namespace evacsim::engine {

class World {
 public:
  virtual ~World() = default;
  // The person can stand here.
  virtual bool IsFree(const Eigen::Vector2d& p) const = 0;
  // Nothing blocks the view between a person standing at a and the UAV at b.
  virtual bool LineOfSight(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const = 0;
  // The same sight line seen from the UAV's end. In the plane it is
  // LineOfSight(uav, person), the order the 2D trial loop has always used.
  virtual bool UavSeesPerson(const Eigen::Vector2d& uav, const Eigen::Vector2d& person) const {
    return LineOfSight(uav, person);
  }
  // The UAV centre is in collision here: counted by the world, whatever the
  // planner believes.
  virtual bool UavCollides(const Eigen::Vector2d& p) const { return !IsFree(p); }
  // Where a person walking from `from` toward `to` for one step ends up: in
  // the plane, `to` if it is free, else `from`. A 3D world slides the
  // person's capsule along what it meets.
  virtual Eigen::Vector2d Walk(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
    return IsFree(to) ? to : from;
  }
  // Heights for the log (0 in the plane): the floor under p, and the UAV's.
  virtual double FloorHeight(const Eigen::Vector2d& /*p*/) const { return 0.0; }
  virtual double UavHeight() const { return 0.0; }
};

}  // namespace evacsim::engine
