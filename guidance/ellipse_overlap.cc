#include "guidance/ellipse_overlap.h"

#include <Eigen/LU>
#include <cmath>

namespace evacsim::guidance {

Overlap TestOverlap(const Ellipse& a, const Ellipse& b) {
  const Eigen::Vector2d v = b.center - a.center;
  const Eigen::Matrix2d ai = a.shape.inverse(), bi = b.shape.inverse();
  // K is convex in s (GH, Theorem 2); golden-section search on (0, 1).
  auto k = [&](double s) {
    const Eigen::Matrix2d m = ai / (1.0 - s) + bi / s;
    return 1.0 - v.dot(m.inverse() * v);
  };
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 1e-9, hi = 1.0 - 1e-9;
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  double k1 = k(x1), k2 = k(x2);
  for (int i = 0; i < 60 && hi - lo > 1e-10; ++i) {
    if (k1 < k2) {
      hi = x2, x2 = x1, k2 = k1;
      x1 = hi - phi * (hi - lo), k1 = k(x1);
    } else {
      lo = x1, x1 = x2, k1 = k2;
      x2 = lo + phi * (hi - lo), k2 = k(x2);
    }
  }
  Overlap out;
  out.s = 0.5 * (lo + hi);
  out.depth = k(out.s);
  out.overlaps = out.depth >= 0.0;
  const Eigen::Matrix2d w = (1.0 - out.s) * a.shape + out.s * b.shape;
  out.point = w.inverse() * ((1.0 - out.s) * a.shape * a.center + out.s * b.shape * b.center);
  return out;
}

}  // namespace evacsim::guidance
