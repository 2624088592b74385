// The paper's simulated target (Sec. IV-B): a cone of view with line of sight.
// Seeing the agent more than stop_distance away, it walks toward it; otherwise
// it stands and turns on the spot to scan.
#pragma once

#include <Eigen/Core>

#include "engine/common/pose2.h"
#include "engine/humans/cone_sight.h"
#include "engine/humans/human.h"
#include "engine/world/world.h"

namespace evacsim::engine {

struct ConeHumanParams {
  double fov_deg = 90.0;
  double range_m = 7.5;
  double speed_mps = 1.0;
  double stop_distance_m = 1.0;
  double scan_rate_rps = 0.8;  // turn rate while scanning (rad/s)

  void Validate() const;  // throws std::invalid_argument naming the field
};

class ConeHuman : public Human {
 public:
  // The world decides what blocks sight and where the person can stand; it
  // must outlive the human.
  ConeHuman(const ConeHumanParams& params, const Pose2& start, const World& world);

  // In the cone (angle and range) and not occluded.
  bool Sees(const Eigen::Vector2d& target) const;
  // One step of dt seconds. A step into occupied space is not taken.
  void Step(const Pose2& agent, double dt) override;

  const Pose2& pose() const override { return pose_; }
  bool saw_agent() const override { return saw_; }

 private:
  ConeHumanParams params_;
  const World& world_;
  ConeSight sight_;
  Pose2 pose_;
  bool saw_ = false;
  double scan_sign_ = 1.0;  // turn toward where the agent was last seen
};

}  // namespace evacsim::engine
