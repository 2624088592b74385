// The check the sweep's options share: a finite value that satisfies its rule.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace evacsim::engine {

// Throws std::invalid_argument "NAME is invalid (got V)" unless v is finite and ok.
inline void CheckOption(const char* name, double v, bool ok) {
  if (!std::isfinite(v) || !ok) {
    std::ostringstream text;
    text << name << " is invalid (got " << v << ")";
    throw std::invalid_argument(text.str());
  }
}

}  // namespace evacsim::engine
