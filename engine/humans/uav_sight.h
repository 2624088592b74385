// How a person perceives the UAV: what one look shows of it. A rendered sight
// (engine/recording/rendered_sight.h) draws the world with the UAV in it and
// runs the detector on the pixels; the cone sight decides by geometry.
#pragma once

#include "engine/common/pose2.h"

namespace evacsim::engine {

struct UavPercept {
  bool seen = false;
  double bearing_rad = 0.0;  // from the person's heading, positive to the left
  double range_m = 0.0;      // as estimated: from the apparent size in an image
};

class UavSight {
 public:
  virtual ~UavSight() = default;
  // The person at `self` looks. `uav` is where the UAV truly is: a rendered
  // sight only draws it into the image the person is given.
  virtual UavPercept Look(const Pose2& self, const Pose2& uav) = 0;
};

}  // namespace evacsim::engine
