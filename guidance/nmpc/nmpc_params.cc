#include "guidance/nmpc/nmpc_params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace evacsim::guidance {

namespace {

[[noreturn]] void Fail(const std::string& name, const std::string& rule, double value) {
  std::ostringstream msg;
  msg << "NMPC parameter " << name << " must be " << rule << " (got " << value << ")";
  throw std::invalid_argument(msg.str());
}

void RequireFinite(const std::string& name, double v) {
  if (!std::isfinite(v)) Fail(name, "finite", v);
}

void RequirePositive(const std::string& name, double v) {
  RequireFinite(name, v);
  if (!(v > 0.0)) Fail(name, "> 0", v);
}

void RequireNonNegative(const std::string& name, double v) {
  RequireFinite(name, v);
  if (!(v >= 0.0)) Fail(name, ">= 0", v);
}

}  // namespace

void NmpcParams::Validate() const {
  if (steps < 2) Fail("steps", ">= 2", steps);
  RequirePositive("horizon_s", horizon_s);
  RequireNonNegative("beta", beta);
  RequireNonNegative("c", c);
  RequireFinite("gamma", gamma);
  if (!(gamma >= 0.0 && gamma <= 1.0)) Fail("gamma", "in [0, 1]", gamma);
  RequireNonNegative("viewpoint_distance", viewpoint_distance);
  RequireNonNegative("control_weight", control_weight);
  RequireNonNegative("personal_space", personal_space);
  RequireNonNegative("personal_space_weight", personal_space_weight);
  RequireFinite("bounds.v_min", bounds.v_min);
  RequirePositive("bounds.v_max", bounds.v_max);
  if (!(bounds.v_min < bounds.v_max)) Fail("bounds.v_min", "< bounds.v_max", bounds.v_min);
  RequirePositive("bounds.omega_max", bounds.omega_max);
  RequirePositive("bounds.a_max", bounds.a_max);
  RequirePositive("bounds.alpha_max", bounds.alpha_max);
}

}  // namespace evacsim::guidance
