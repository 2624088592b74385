// An obstacle-free ellipse of the offline map.
#pragma once

#include <Eigen/Core>
#include <string>

namespace evacsim::guidance {

// The set {p : (p - center)^T shape (p - center) <= 1}, in metres.
struct Ellipse {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Matrix2d shape = Eigen::Matrix2d::Identity();

  // (p - center)^T shape (p - center): below 1 inside, 1 on the boundary.
  double Level(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = p - center;
    return d.dot(shape * d);
  }
  // d Level / d p = 2 shape (p - center): the ellipse constraints' gradient.
  Eigen::Vector2d LevelGradient(const Eigen::Vector2d& p) const {
    return 2.0 * shape * (p - center);
  }
  bool Contains(const Eigen::Vector2d& p, double tolerance = 0.0) const {
    return Level(p) <= 1.0 + tolerance;
  }
};

// Semi-axes a, b (metres) along a frame turned counter-clockwise by `angle`
// (rad). Throws std::invalid_argument unless a and b are finite and > 0.
Ellipse EllipseFromAxes(const Eigen::Vector2d& center, double a, double b, double angle = 0.0);

// The centre is finite and the shape matrix finite, symmetric and positive
// definite. Does not allocate.
bool IsWellFormed(const Ellipse& ellipse);
// Throws std::invalid_argument naming `name` unless IsWellFormed.
void ValidateEllipse(const Ellipse& ellipse, const std::string& name);

}  // namespace evacsim::guidance
