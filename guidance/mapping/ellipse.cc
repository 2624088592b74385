#include "guidance/mapping/ellipse.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace evacsim::guidance {

namespace {

bool Symmetric(const Eigen::Matrix2d& s) {
  return std::abs(s(0, 1) - s(1, 0)) <= 1e-9 * (1.0 + s.cwiseAbs().maxCoeff());
}

// Sylvester's criterion on the 2x2 matrix.
bool PositiveDefinite(const Eigen::Matrix2d& s) {
  return s(0, 0) > 0.0 && s(0, 0) * s(1, 1) - s(0, 1) * s(1, 0) > 0.0;
}

}  // namespace

Ellipse EllipseFromAxes(const Eigen::Vector2d& center, double a, double b, double angle) {
  if (!(a > 0.0) || !(b > 0.0) || !std::isfinite(a) || !std::isfinite(b)) {
    throw std::invalid_argument("ellipse semi-axes must be finite and > 0");
  }
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(angle).toRotationMatrix();
  Ellipse e;
  e.center = center;
  e.shape = r * Eigen::Vector2d(1.0 / (a * a), 1.0 / (b * b)).asDiagonal() * r.transpose();
  e.shape(1, 0) = e.shape(0, 1);  // exactly symmetric
  return e;
}

bool IsWellFormed(const Ellipse& e) {
  return e.center.allFinite() && e.shape.allFinite() && Symmetric(e.shape) &&
         PositiveDefinite(e.shape);
}

void ValidateEllipse(const Ellipse& e, const std::string& name) {
  if (!e.center.allFinite()) {
    throw std::invalid_argument(name + ".center must be finite");
  }
  if (!e.shape.allFinite()) {
    throw std::invalid_argument(name + ".shape must be finite");
  }
  if (!Symmetric(e.shape)) throw std::invalid_argument(name + ".shape must be symmetric");
  if (!PositiveDefinite(e.shape)) {
    std::ostringstream msg;
    msg << name << ".shape must be positive definite (got [[" << e.shape(0, 0) << ", "
        << e.shape(0, 1) << "], [" << e.shape(1, 0) << ", " << e.shape(1, 1) << "]])";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace evacsim::guidance
