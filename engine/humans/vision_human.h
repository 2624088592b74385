// A scripted person who follows only what their eyes show them (issue 14):
// each perception step they look (a rendered first-person view and the UAV
// detector, through UavSight), turn toward the UAV they see and walk to it
// until within the stop distance; having lost it, they stand and scan,
// turning first toward the side where they last saw it.
#pragma once

#include <limits>

#include "engine/humans/human.h"
#include "engine/humans/uav_sight.h"
#include "engine/world/world.h"

namespace evacsim::engine {

struct VisionHumanParams {
  double speed_mps = 1.0;
  double stop_distance_m = 1.0;
  double scan_rate_rps = 0.8;
  double perception_hz = 10.0;  // looks per second; between looks it acts on the last one

  void Validate() const;  // throws std::invalid_argument naming the field
};

class VisionHuman : public Human {
 public:
  // The world (where the person can walk) and the sight must outlive the human.
  VisionHuman(const VisionHumanParams& params, const Pose2& start, const World& world,
              UavSight& sight);

  // Looks when a perception step is due, then turns, walks or scans.
  void Step(const Pose2& uav, double dt) override;
  const Pose2& pose() const override { return pose_; }
  // The last look saw the UAV.
  bool saw_agent() const override { return percept_.seen; }
  const UavPercept& last_percept() const { return percept_; }

 private:
  void Look(const Pose2& uav);

  VisionHumanParams params_;
  const World& world_;
  UavSight& sight_;
  Pose2 pose_;
  UavPercept percept_;
  double since_look_s_ = std::numeric_limits<double>::infinity();  // the first step looks
  double remaining_m_ = 0.0;  // how far the UAV is, as last seen, less what was walked since
  double scan_sign_ = 1.0;    // +1 turns left
};

}  // namespace evacsim::engine
