#include "engine/humans/cone_human.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/common/check_parameter.h"

namespace evacsim::engine {

void ConeHumanParams::Validate() const {
  CheckParameter("human.fov_deg", fov_deg, fov_deg > 0.0 && fov_deg <= 360.0);
  CheckParameter("human.range", range_m, range_m > 0.0);
  CheckParameter("human.speed", speed_mps, speed_mps >= 0.0);
  CheckParameter("human.stop_distance", stop_distance_m, stop_distance_m >= 0.0);
  CheckParameter("human.scan_rate", scan_rate_rps, scan_rate_rps >= 0.0);
}

ConeHuman::ConeHuman(const ConeHumanParams& params, const Pose2& start, const World& world)
    : params_(params), world_(world), sight_(params.fov_deg, params.range_m, world), pose_(start) {
  params_.Validate();
}

bool ConeHuman::Sees(const Eigen::Vector2d& target) const {
  return sight_.Percept(pose_, Pose2{target, 0.0}).seen;
}

void ConeHuman::Step(const Pose2& uav, double dt) {
  const Eigen::Vector2d& agent = uav.position;
  saw_ = Sees(agent);
  if (!saw_) {
    pose_.yaw = WrapAngle(pose_.yaw + scan_sign_ * params_.scan_rate_rps * dt);
    return;
  }
  const Eigen::Vector2d d = agent - pose_.position;
  const double dist = d.norm();
  const double bearing = Heading(d);
  scan_sign_ = WrapAngle(bearing - pose_.yaw) >= 0.0 ? 1.0 : -1.0;
  pose_.yaw = bearing;  // keeps the guide in the middle of the view
  if (dist <= params_.stop_distance_m) return;
  const double step_len = std::min(params_.speed_mps * dt, dist - params_.stop_distance_m);
  const Eigen::Vector2d next = pose_.position + d / dist * step_len;
  pose_.position = world_.Walk(pose_.position, next);
}

}  // namespace evacsim::engine
