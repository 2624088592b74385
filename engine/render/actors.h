// Where the UAV and the person are in one rendered frame.
#pragma once

#include <Eigen/Core>

namespace evacsim::engine {

struct Actors {
  Eigen::Vector3d uav = Eigen::Vector3d::Zero();  // the UAV's centre
  double uav_yaw = 0.0;
  Eigen::Vector3d human_feet = Eigen::Vector3d::Zero();
  double human_yaw = 0.0;
  double walk_phase = 0.0;  // radians; the legs swing with it
  double walking = 0.0;     // 0 standing .. 1 walking
  bool draw_uav = true;
  bool draw_human = true;  // off in the person's own view
};

}  // namespace evacsim::engine
