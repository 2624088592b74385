// The hand-off baseline (Nayyar et al., as the paper re-implements it): no
// guiding agent; the person follows checkpoints on a fixed global path at
// walking speed, with Gaussian noise added to the position every period.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/sim/trial.h"
#include "engine/world/world.h"

namespace evacsim::engine {

struct HandoffConfig {
  double speed_mps = 1.0;
  double noise_sigma_m = 0.15;  // per axis, added every period
  double checkpoint_spacing_m = 1.0;
  double checkpoint_radius_m = 0.5;  // a checkpoint is passed this close
  double dt_s = 0.1;
  double max_time_s = 300.0;
  double exit_radius_m = 1.0;
  std::uint64_t seed = 0;

  void Validate() const;  // throws std::invalid_argument naming the field
};

// `path` runs from the person's start to the exit (its last point). The
// noise comes from the seed alone; a noisy step into an obstacle is not
// taken. The result has no UAV: attention_rate is 0 and the steps' UAV
// states are zero.
TrialResult RunHandoffTrial(const World& world, const std::vector<Eigen::Vector2d>& path,
                            const HandoffConfig& config);

}  // namespace evacsim::engine
