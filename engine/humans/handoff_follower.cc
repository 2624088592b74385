#include "engine/humans/handoff_follower.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/common/check_parameter.h"

namespace evacsim::engine {

void HandoffFollowerParams::Validate() const {
  CheckParameter("hand-off speed", speed_mps, speed_mps > 0.0);
  CheckParameter("hand-off noise_sigma", noise_sigma_m, noise_sigma_m >= 0.0);
  CheckParameter("hand-off checkpoint_spacing", checkpoint_spacing_m, checkpoint_spacing_m > 0.0);
  CheckParameter("hand-off checkpoint_radius", checkpoint_radius_m, checkpoint_radius_m > 0.0);
}

namespace {

// Points every `spacing` metres along the polyline, and its last point.
std::vector<Eigen::Vector2d> Checkpoints(const std::vector<Eigen::Vector2d>& path, double spacing) {
  std::vector<Eigen::Vector2d> out;
  double carry = 0.0;  // distance along the current segment to the next checkpoint
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d d = path[i + 1] - path[i];
    const double len = d.norm();
    double s = spacing - carry;
    for (; s < len; s += spacing) out.push_back(path[i] + d * (s / len));
    carry = len - (s - spacing);
  }
  out.push_back(path.back());
  return out;
}

const std::vector<Eigen::Vector2d>& CheckedPath(const std::vector<Eigen::Vector2d>& path) {
  if (path.size() < 2) throw std::invalid_argument("hand-off path needs a start and an exit");
  for (const Eigen::Vector2d& p : path) {
    if (!p.allFinite()) throw std::invalid_argument("hand-off path has a non-finite point");
  }
  return path;
}

const HandoffFollowerParams& Validated(const HandoffFollowerParams& params) {
  params.Validate();
  return params;
}

}  // namespace

HandoffFollower::HandoffFollower(const HandoffFollowerParams& params,
                                 const std::vector<Eigen::Vector2d>& path, const World& world)
    : params_(Validated(params)),
      world_(world),
      checkpoints_(Checkpoints(CheckedPath(path), params.checkpoint_spacing_m)),
      rng_(params.seed),
      noise_(0.0, params.noise_sigma_m),
      pose_{path.front(), 0.0} {}

void HandoffFollower::Step(const Pose2& /*uav*/, double dt) {
  while (next_ + 1 < checkpoints_.size() &&
         (checkpoints_[next_] - pose_.position).norm() <= params_.checkpoint_radius_m) {
    ++next_;
  }
  const Eigen::Vector2d to = checkpoints_[next_] - pose_.position;
  const double dist = to.norm();
  Eigen::Vector2d step = Eigen::Vector2d::Zero();
  if (dist > 1e-9) {
    step = to * (std::min(params_.speed_mps * dt, dist) / dist);
    pose_.yaw = Heading(to);
  }
  // Both noise draws are made every step, so the stream does not depend on
  // which steps were blocked.
  const Eigen::Vector2d jitter(noise_(rng_), noise_(rng_));
  pose_.position = world_.Walk(pose_.position, pose_.position + step);
  pose_.position = world_.Walk(pose_.position, pose_.position + jitter);
}

}  // namespace evacsim::engine
