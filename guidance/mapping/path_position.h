// Where a point lies along a polyline (a route's waypoints): the nearest
// point on it and the distance along it from its start.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace evacsim::guidance {

struct PathPosition {
  std::size_t segment = 0;  // from path[segment] to path[segment + 1]
  double fraction = 0.0;    // along that segment, 0..1
  double arc_m = 0.0;       // from path[0] along the path
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
};

// The point of `path` (at least two points) nearest to p; the first of equals.
PathPosition NearestOnPath(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& p);

// The point arc_m along `path` from its start, clamped to its ends.
Eigen::Vector2d PointAlongPath(const std::vector<Eigen::Vector2d>& path, double arc_m);

}  // namespace evacsim::guidance
