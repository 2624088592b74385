#include "engine/world/ellipse_world.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace evacsim::engine {

EllipseWorld::EllipseWorld(std::vector<guidance::Ellipse> free_space)
    : free_space_(std::move(free_space)) {
  if (free_space_.empty()) throw std::invalid_argument("world has no free-space ellipse");
  for (size_t i = 0; i < free_space_.size(); ++i) {
    guidance::ValidateEllipse(free_space_[i], "world ellipse " + std::to_string(i));
  }
}

bool EllipseWorld::IsFree(const Eigen::Vector2d& p) const {
  return std::any_of(free_space_.begin(), free_space_.end(),
                     [&](const guidance::Ellipse& e) { return e.Contains(p); });
}

bool EllipseWorld::LineOfSight(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  constexpr double step = 0.05;
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  for (int i = 0; i <= n; ++i) {
    if (!IsFree(a + (b - a) * (static_cast<double>(i) / n))) return false;
  }
  return true;
}

}  // namespace evacsim::engine
