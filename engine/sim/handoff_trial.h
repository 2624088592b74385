// A trial of the hand-off baseline: no UAV; the person (HandoffFollower)
// follows checkpoints on the fixed global path until the exit or the time cap.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/humans/handoff_follower.h"
#include "engine/sim/trial.h"
#include "engine/world/world.h"

namespace evacsim::engine {

struct HandoffConfig : HandoffFollowerParams {
  double dt_s = 0.1;
  double max_time_s = 300.0;
  double exit_radius_m = 1.0;

  void Validate() const;  // throws std::invalid_argument naming the field
};

// `path` runs from the person's start to the exit (its last point). The
// result has no UAV: attention_rate is 0 and the steps' UAV states are zero.
TrialResult RunHandoffTrial(const World& world, const std::vector<Eigen::Vector2d>& path,
                            const HandoffConfig& config);

}  // namespace evacsim::engine
