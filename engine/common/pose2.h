// A pose in the plane and the angle helpers every 2D model uses.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace evacsim::engine {

struct Pose2 {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double yaw = 0.0;
};

// a in [-pi, pi].
inline double WrapAngle(double a) {
  return std::remainder(a, 2.0 * M_PI);
}

inline double DegToRad(double degrees) {
  return degrees * M_PI / 180.0;
}

// The direction of d, in [-pi, pi].
inline double Heading(const Eigen::Vector2d& d) {
  return std::atan2(d.y(), d.x());
}

}  // namespace evacsim::engine
