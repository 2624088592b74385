#include "engine/sim/handoff_trial.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/common/check_parameter.h"

namespace evacsim::engine {

void HandoffConfig::Validate() const {
  HandoffFollowerParams::Validate();
  CheckParameter("hand-off dt", dt_s, dt_s > 0.0);
  CheckParameter("hand-off max_time", max_time_s, max_time_s > 0.0);
  CheckParameter("hand-off exit_radius", exit_radius_m, exit_radius_m > 0.0);
}

TrialResult RunHandoffTrial(const World& world, const std::vector<Eigen::Vector2d>& path,
                            const HandoffConfig& config) {
  config.Validate();
  HandoffFollower human(config, path, world);
  const Eigen::Vector2d exit = path.back();
  TrialResult result;
  const int max_steps = static_cast<int>(std::ceil(config.max_time_s / config.dt_s));
  result.steps.reserve(max_steps);
  for (int i = 0; i < max_steps; ++i) {
    human.Step(Pose2{}, config.dt_s);
    TrialStep s;
    s.t = i * config.dt_s;
    s.human = human.pose();
    s.human_z = world.FloorHeight(s.human.position);
    s.leg = human.checkpoint();
    result.steps.push_back(s);
    if ((human.pose().position - exit).norm() <= config.exit_radius_m) {
      result.reached = true;
      break;
    }
  }
  result.tmt_s = static_cast<double>(result.steps.size()) * config.dt_s;
  return result;
}

}  // namespace evacsim::engine
