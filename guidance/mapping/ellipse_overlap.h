// Whether two ellipses overlap, by the Gilitschenski-Hanebeck criterion
// ("A Robust Computational Test for Overlap of Two Arbitrary-dimensional
// Ellipsoids in Fault-Detection of Kalman Filters", FUSION 2012), and the
// point of the overlap deepest inside both.
#pragma once

#include <Eigen/Core>

#include "guidance/mapping/ellipse.h"

namespace evacsim::guidance {

struct Overlap {
  bool overlaps = false;
  // min over s in (0, 1) of K(s) = 1 - v' (A^-1 / (1 - s) + B^-1 / s)^-1 v,
  // with A, B the shape matrices and v the difference of the centres. The
  // ellipses overlap iff it is >= 0. It equals 1 - the level of `point` in
  // both ellipses, which is how it is computed.
  double depth = 0.0;
  double s = 0.5;  // the minimiser
  // argmin_x max(level_a(x), level_b(x)) = argmin_x (1 - s) level_a + s level_b.
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
};

Overlap TestOverlap(const Ellipse& a, const Ellipse& b);

}  // namespace evacsim::guidance
