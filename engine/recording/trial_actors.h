// The actors of each step of a trial, for rendering it: the UAV at its
// flight height, the person on the floor under them, their legs swinging
// with the distance walked.
#pragma once

#include <vector>

#include "engine/render/actors.h"
#include "engine/sim/trial.h"

namespace evacsim::engine {

// The actors step by step, as a trial runs: the legs' phase goes on with
// the distance walked since the last step.
class ActorsTrack {
 public:
  // `start` is the person's pose before the first step.
  ActorsTrack(const Pose2& start, double dt_s);
  Actors Next(const TrialStep& step);

 private:
  Eigen::Vector2d last_;
  double dt_s_;
  double phase_ = 0.0;
};

// One per step, in order; `start` is the person's pose before the first.
std::vector<Actors> TrialActors(const std::vector<TrialStep>& steps, const Pose2& start,
                                double dt_s);

// The step at time t (clamped to the trial), for stills.
int StepAt(const std::vector<TrialStep>& steps, double t_s);

}  // namespace evacsim::engine
