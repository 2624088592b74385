// A person being guided, as the trial loop talks to one: each control period
// the person perceives the UAV and acts on what they perceived; the loop reads
// the pose and whether the UAV was seen (the attention metric).
#pragma once

#include "engine/common/pose2.h"

namespace evacsim::engine {

class Human {
 public:
  virtual ~Human() = default;
  // One period of dt seconds with the UAV at `uav` (its centre in the plane
  // and its heading: what a rendered view of it shows).
  virtual void Step(const Pose2& uav, double dt) = 0;
  virtual const Pose2& pose() const = 0;
  // The person saw the UAV in the last Step.
  virtual bool saw_agent() const = 0;
};

}  // namespace evacsim::engine
