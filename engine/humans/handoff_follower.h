// The person of the hand-off baseline (Nayyar et al., as the paper
// re-implements it): no guiding agent is watched; the person follows
// checkpoints on a fixed global path at walking speed, with Gaussian noise
// added to the position every period.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "engine/humans/human.h"
#include "engine/world/world.h"

namespace evacsim::engine {

struct HandoffFollowerParams {
  double speed_mps = 1.0;
  double noise_sigma_m = 0.15;  // per axis, added every period
  double checkpoint_spacing_m = 1.0;
  double checkpoint_radius_m = 0.5;  // a checkpoint is passed this close
  std::uint64_t seed = 0;

  void Validate() const;  // throws std::invalid_argument naming the field
};

class HandoffFollower : public Human {
 public:
  // `path` runs from the person's start to the exit (its last point); the
  // world must outlive the follower. Throws std::invalid_argument on a bad
  // path or parameter.
  HandoffFollower(const HandoffFollowerParams& params, const std::vector<Eigen::Vector2d>& path,
                  const World& world);

  // The UAV is ignored. The noise comes from the seed alone, and a noisy step
  // into an obstacle is not taken.
  void Step(const Pose2& uav, double dt) override;
  const Pose2& pose() const override { return pose_; }
  bool saw_agent() const override { return false; }

  int checkpoint() const { return static_cast<int>(next_); }  // the one walked to

 private:
  HandoffFollowerParams params_;
  const World& world_;
  std::vector<Eigen::Vector2d> checkpoints_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
  Pose2 pose_;
  size_t next_ = 0;
};

}  // namespace evacsim::engine
