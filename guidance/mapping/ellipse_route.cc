#include "guidance/mapping/ellipse_route.h"

#include <algorithm>
#include <queue>

#include "guidance/mapping/ellipse_overlap.h"

namespace evacsim::guidance {

bool BuildEllipseRoute(const std::vector<Ellipse>& ellipses, const Eigen::Vector2d& start,
                       const Eigen::Vector2d& goal, Route* route) {
  const int n = static_cast<int>(ellipses.size());
  // Breadth-first from every ellipse that holds the start; the first ellipse
  // reached that holds the goal ends the chain of fewest ellipses.
  std::vector<int> parent(n, -2);  // -2: not reached, -1: a root
  std::queue<int> queue;
  for (int i = 0; i < n; ++i) {
    if (ellipses[i].Contains(start)) parent[i] = -1, queue.push(i);
  }
  int last = -1;
  while (!queue.empty() && last < 0) {
    const int i = queue.front();
    queue.pop();
    if (ellipses[i].Contains(goal)) {
      last = i;
      break;
    }
    for (int j = 0; j < n; ++j) {
      if (parent[j] == -2 && TestOverlap(ellipses[i], ellipses[j]).overlaps) {
        parent[j] = i;
        queue.push(j);
      }
    }
  }
  if (last < 0) return false;
  std::vector<int> chain;
  for (int i = last; i >= 0; i = parent[i]) chain.push_back(i);
  std::reverse(chain.begin(), chain.end());

  Route out;
  for (size_t k = 0; k < chain.size(); ++k) {
    out.ellipses.push_back(ellipses[chain[k]]);
    Eigen::Vector2d waypoint = goal;
    if (k + 1 < chain.size()) {
      const Overlap o = TestOverlap(ellipses[chain[k]], ellipses[chain[k + 1]]);
      if (!(o.depth > 0.0)) return false;  // touching only on the boundary
      waypoint = o.point;                  // the deepest point of both
    }
    out.waypoints.push_back(waypoint);
  }
  *route = std::move(out);
  return true;
}

}  // namespace evacsim::guidance
