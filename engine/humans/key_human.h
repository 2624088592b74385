// A person steering an avatar with keys (issue 14), as a key file
// (key_script.h) tells: turn keys turn the person, the others walk them
// forward, back or sideways. The same script replays the same trajectory bit
// for bit; the attention metric is what the person's sight shows of the UAV.
#pragma once

#include "engine/common/pose2.h"
#include "engine/humans/human.h"
#include "engine/humans/key_script.h"
#include "engine/humans/uav_sight.h"
#include "engine/world/world.h"

namespace evacsim::engine {

struct KeyHumanParams {
  double speed_mps = 1.0;      // while forward, back or a strafe key is held
  double turn_rate_rps = 1.2;  // while a turn key is held (rad/s)

  void Validate() const;  // throws std::invalid_argument naming the field
};

class KeyHuman : public Human {
 public:
  // The world, and the sight if given, must outlive the human. Without a
  // sight the person never sees the UAV. Throws std::invalid_argument on a
  // bad parameter.
  KeyHuman(const KeyHumanParams& params, KeyScript script, const Pose2& start, const World& world,
           UavSight* sight = nullptr);

  // Step i covers [i dt, (i + 1) dt), with the same dt every step. Each key
  // counts for the part of the step it is held: the turn comes first, then
  // the walk along the new heading, through World::Walk. Then the person
  // looks at the UAV.
  void Step(const Pose2& uav, double dt) override;
  const Pose2& pose() const override { return pose_; }
  bool saw_agent() const override { return saw_; }

  // A live recorder adds the holds as the person presses keys: a step reads
  // the holds that start before its end, so a hold added before the step
  // that it starts in counts in full.
  KeyScript& script() { return script_; }

 private:
  KeyHumanParams params_;
  KeyScript script_;
  const World& world_;
  UavSight* sight_;
  Pose2 pose_;
  bool saw_ = false;
  long long steps_ = 0;  // taken so far: times are counted, not summed
};

}  // namespace evacsim::engine
