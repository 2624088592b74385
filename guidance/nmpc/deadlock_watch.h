// Ours (DESIGN.md, "Breaking a deadlock"): notices a guide and a person who
// stand still together. The person stops within their stop distance of the
// guide, and a guide that hovers there, because its plan puts off the move
// that would lead on, holds them both for good (the Table I sweep had 19 such
// trials of 240). The watch sees it from the two positions alone, so that it
// works in any world: both have stood within still_radius_m of where they
// were for still_time_s, near_m or less apart. The guide then breaks the
// deadlock (Guide: the planned switch into the next ellipse is brought
// forward and the personal space is lifted) until the person has walked
// release_m, or for at most max_break_s.
#pragma once

#include <Eigen/Core>

namespace evacsim::guidance {

struct DeadlockParams {
  double still_time_s = 3.0;
  double still_radius_m = 0.3;
  double near_m = 1.6;
  double release_m = 0.5;
  double max_break_s = 20.0;
  void Validate() const;  // throws std::invalid_argument naming the field
};

class DeadlockWatch {
 public:
  explicit DeadlockWatch(const DeadlockParams& params = {});  // throws on bad params

  // Once a control period, `dt_s` after the previous one, with the person's
  // (last known) and the guide's positions. Returns breaking().
  bool Update(double dt_s, const Eigen::Vector2d& person, const Eigen::Vector2d& guide);
  bool breaking() const { return breaking_; }
  int breaks() const { return breaks_; }  // begun so far
  void Reset();

 private:
  void Anchor(const Eigen::Vector2d& person, const Eigen::Vector2d& guide);

  DeadlockParams params_;
  bool anchored_ = false;
  Eigen::Vector2d person_at_ = Eigen::Vector2d::Zero(), guide_at_ = Eigen::Vector2d::Zero();
  double still_s_ = 0.0;  // since the anchors were set, or since the break began
  bool breaking_ = false;
  int breaks_ = 0;
};

}  // namespace evacsim::guidance
