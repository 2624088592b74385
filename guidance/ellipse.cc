#include "guidance/ellipse.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace evacsim::guidance {

void ValidateEllipse(const Ellipse& e, const std::string& name) {
  if (!e.center.allFinite()) {
    throw std::invalid_argument(name + ".center must be finite");
  }
  if (!e.shape.allFinite()) {
    throw std::invalid_argument(name + ".shape must be finite");
  }
  const double asym = std::abs(e.shape(0, 1) - e.shape(1, 0));
  if (asym > 1e-9 * (1.0 + e.shape.cwiseAbs().maxCoeff())) {
    throw std::invalid_argument(name + ".shape must be symmetric");
  }
  // Sylvester's criterion on the 2x2 matrix.
  const double det = e.shape(0, 0) * e.shape(1, 1) - e.shape(0, 1) * e.shape(1, 0);
  if (!(e.shape(0, 0) > 0.0) || !(det > 0.0)) {
    std::ostringstream msg;
    msg << name << ".shape must be positive definite (got [[" << e.shape(0, 0) << ", "
        << e.shape(0, 1) << "], [" << e.shape(1, 0) << ", " << e.shape(1, 1) << "]])";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace evacsim::guidance
