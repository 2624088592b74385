// The check every parameter struct's Validate() makes of a number.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace evacsim::engine {

// Throws std::invalid_argument "NAME is invalid (got V)" unless v is finite and ok.
inline void CheckParameter(const std::string& name, double v, bool ok) {
  if (!std::isfinite(v) || !ok) {
    throw std::invalid_argument(name + " is invalid (got " + std::to_string(v) + ")");
  }
}

}  // namespace evacsim::engine
