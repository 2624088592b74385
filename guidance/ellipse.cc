#include "guidance/ellipse.h"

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
