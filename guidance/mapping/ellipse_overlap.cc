#include "guidance/mapping/ellipse_overlap.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace evacsim::guidance {

Overlap TestOverlap(const Ellipse& a, const Ellipse& b) {
  // For s in [0, 1], x(s) minimises (1 - s) level_a + s level_b, and by
  // duality min_x max(level_a, level_b) = max_s of that minimum = 1 - min_s
  // K(s). At the optimum the two levels are equal: level_b(x(s)) -
  // level_a(x(s)) falls from >= 0 at s = 0 (x = a's centre) to <= 0 at s = 1,
  // so bisection on its sign finds s* to machine precision. (Minimising the
  // flat K directly pins s to about 1e-8 only.)
  auto point = [&](double t) -> Eigen::Vector2d {
    const Eigen::Matrix2d w = (1.0 - t) * a.shape + t * b.shape;
    return w.inverse() * ((1.0 - t) * a.shape * a.center + t * b.shape * b.center);
  };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 100 && hi - lo > 1e-16; ++i) {
    const double mid = 0.5 * (lo + hi);
    const Eigen::Vector2d x = point(mid);
    (b.Level(x) > a.Level(x) ? lo : hi) = mid;
  }
  Overlap out;
  out.s = 0.5 * (lo + hi);
  out.point = point(out.s);
  out.depth = 1.0 - std::max(a.Level(out.point), b.Level(out.point));
  out.overlaps = out.depth >= 0.0;
  return out;
}

}  // namespace evacsim::guidance
