#include "guidance/mapping/path_position.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evacsim::guidance {

PathPosition NearestOnPath(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& p) {
  PathPosition best;
  double best_d = std::numeric_limits<double>::infinity();
  double arc = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d d = path[i + 1] - path[i];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - path[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = path[i] + t * d;
    const double dist = (q - p).norm();
    if (dist < best_d) {
      best_d = dist;
      best = {i, t, arc + t * std::sqrt(len2), q};
    }
    arc += std::sqrt(len2);
  }
  if (path.size() == 1) best.point = path[0];
  return best;
}

Eigen::Vector2d PointAlongPath(const std::vector<Eigen::Vector2d>& path, double arc_m) {
  double left = std::max(0.0, arc_m);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = (path[i + 1] - path[i]).norm();
    if (left <= len && len > 0.0) return path[i] + (path[i + 1] - path[i]) * (left / len);
    left -= len;
  }
  return path.back();
}

}  // namespace evacsim::guidance
