// Routing through a given union of ellipses (scenes whose world is a list of
// ellipses, not a map).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "guidance/mapping/ellipse.h"
#include "guidance/mapping/route.h"

namespace evacsim::guidance {

// The route through a union of ellipses from `start` to `goal`: the chain of
// fewest ellipses from one holding the start to one holding the goal, by
// breadth-first search over overlapping pairs (Gilitschenski-Hanebeck). Each
// waypoint is the deepest point of its ellipse and the next; the last is the
// goal.
// With start and goal in one ellipse the route is that ellipse alone. Returns
// false when the start or the goal is in no ellipse or no chain joins them.
bool BuildEllipseRoute(const std::vector<Ellipse>& ellipses, const Eigen::Vector2d& start,
                       const Eigen::Vector2d& goal, Route* route);

}  // namespace evacsim::guidance
