// A route through the ellipse map: the legs the UAV flies, one ellipse and
// one sequential goal each.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "guidance/mapping/ellipse.h"

namespace evacsim::guidance {

// Leg i is flown inside ellipses[i] toward waypoints[i], a point inside
// ellipses[i] and ellipses[i + 1]; the last waypoint is the exit.
struct Route {
  std::vector<Ellipse> ellipses;
  std::vector<Eigen::Vector2d> waypoints;
};

}  // namespace evacsim::guidance
