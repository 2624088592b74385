#include "engine/humans/vision_human.h"

#include <algorithm>
#include <cmath>

#include "engine/common/check_parameter.h"

namespace evacsim::engine {

void VisionHumanParams::Validate() const {
  CheckParameter("human.speed", speed_mps, speed_mps >= 0.0);
  CheckParameter("human.stop_distance", stop_distance_m, stop_distance_m >= 0.0);
  CheckParameter("human.scan_rate", scan_rate_rps, scan_rate_rps >= 0.0);
  CheckParameter("human.perception_rate", perception_hz, perception_hz > 0.0);
}

VisionHuman::VisionHuman(const VisionHumanParams& params, const Pose2& start, const World& world,
                         UavSight& sight)
    : params_(params), world_(world), sight_(sight), pose_(start) {
  params_.Validate();
}

void VisionHuman::Look(const Pose2& uav) {
  percept_ = sight_.Look(pose_, uav);
  if (!percept_.seen) return;
  // The side it was seen on is where to look first once it is lost.
  if (percept_.bearing_rad != 0.0) scan_sign_ = percept_.bearing_rad > 0.0 ? 1.0 : -1.0;
  pose_.yaw = WrapAngle(pose_.yaw + percept_.bearing_rad);  // the UAV in the middle of the view
  remaining_m_ = percept_.range_m;
}

void VisionHuman::Step(const Pose2& uav, double dt) {
  const double period = 1.0 / params_.perception_hz;
  since_look_s_ += dt;
  // A look is due once a period has passed (to a nanosecond: a step of
  // exactly the period looks every step).
  if (since_look_s_ >= period - 1e-9) {
    Look(uav);
    since_look_s_ = 0.0;
  }
  if (!percept_.seen) {
    pose_.yaw = WrapAngle(pose_.yaw + scan_sign_ * params_.scan_rate_rps * dt);
    return;
  }
  const double step_m = std::min(params_.speed_mps * dt, remaining_m_ - params_.stop_distance_m);
  if (step_m <= 0.0) return;
  const Eigen::Vector2d heading(std::cos(pose_.yaw), std::sin(pose_.yaw));
  const Eigen::Vector2d from = pose_.position;
  pose_.position = world_.Walk(from, from + step_m * heading);
  remaining_m_ -= (pose_.position - from).norm();
}

}  // namespace evacsim::engine
