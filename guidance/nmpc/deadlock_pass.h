// Ours (issue 15, DESIGN.md "Breaking a deadlock"): the guide gets a person
// who stands facing it walking again. The person stops within their stop
// distance of the guide; the guide holds where the viewpoint is, and the
// viewpoint, clipped by a wall 1-2 m ahead of the person or placed among the
// personal space, is about where the guide already is. In a corridor or door
// 1-2 m wide with the guide on the far side of the person, going round means
// crossing the personal space, and the local NMPC, warm started from
// hovering, never finds that plan. Neither moves again.
//
// The pass notices this (the person has stood still for a few seconds with
// the guide near) and gives the NMPC a viewpoint on the route ahead of the
// person, beyond their stop distance, with the personal space off (the UAV
// flies above head height: passing close by is possible, and the personal
// space is a comfort term), until the person walks again.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace evacsim::guidance {

struct DeadlockPassParams {
  double still_time_s = 3.0;    // the person has stood this long ...
  double still_radius_m = 0.3;  // ... within this of one point
  double near_m = 1.6;          // with the guide this near them
  double lead_m = 2.0;          // the pass's viewpoint: this far ahead along the route
  double max_time_s = 15.0;     // a pass ends after this, walking again or not
  void Validate() const;        // throws std::invalid_argument naming the field
};

class DeadlockPass {
 public:
  // `path` runs from the start to the exit (the route's waypoints, at least
  // two points): ahead is measured along it.
  DeadlockPass(const DeadlockPassParams& params, std::vector<Eigen::Vector2d> path);

  // Once a control period at time t, with the person's (last known) and the
  // guide's positions. Returns whether a pass is on.
  bool Update(double t, const Eigen::Vector2d& person, const Eigen::Vector2d& guide);
  bool passing() const { return passing_; }
  // While passing: the point lead_m ahead of the person along the path.
  const Eigen::Vector2d& viewpoint() const { return viewpoint_; }
  int passes() const { return passes_; }  // begun so far

 private:
  DeadlockPassParams params_;
  std::vector<Eigen::Vector2d> path_;
  Eigen::Vector2d still_at_ = Eigen::Vector2d::Constant(1e300);
  double still_since_ = 0.0;
  bool passing_ = false;
  double pass_began_ = 0.0;
  Eigen::Vector2d viewpoint_ = Eigen::Vector2d::Zero();
  int passes_ = 0;
};

}  // namespace evacsim::guidance
