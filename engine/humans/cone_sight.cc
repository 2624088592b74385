#include "engine/humans/cone_sight.h"

#include <cmath>

namespace evacsim::engine {

ConeSight::ConeSight(double fov_deg, double range_m, const World& world)
    : half_fov_rad_(0.5 * DegToRad(fov_deg)), range_m_(range_m), world_(world) {}

UavPercept ConeSight::Percept(const Pose2& self, const Pose2& uav) const {
  UavPercept p;
  const Eigen::Vector2d d = uav.position - self.position;
  p.range_m = d.norm();
  p.bearing_rad = p.range_m > 1e-9 ? WrapAngle(Heading(d) - self.yaw) : 0.0;
  p.seen = p.range_m <= range_m_ && std::abs(p.bearing_rad) <= half_fov_rad_ &&
           world_.LineOfSight(self.position, uav.position);
  return p;
}

}  // namespace evacsim::engine
