// The paper's geometric sight (Sec. IV-B) as a UavSight: the UAV is seen in
// the cone's angle and range with a clear line of sight, at its true bearing
// and range. 2D worlds have no image to look at, so a person who needs a
// sight (the key-file human) sees with this one there.
#pragma once

#include "engine/humans/uav_sight.h"
#include "engine/world/world.h"

namespace evacsim::engine {

class ConeSight : public UavSight {
 public:
  // The world must outlive the sight.
  ConeSight(double fov_deg, double range_m, const World& world);
  UavPercept Look(const Pose2& self, const Pose2& uav) override { return Percept(self, uav); }
  UavPercept Percept(const Pose2& self, const Pose2& uav) const;

 private:
  double half_fov_rad_;
  double range_m_;
  const World& world_;
};

}  // namespace evacsim::engine
