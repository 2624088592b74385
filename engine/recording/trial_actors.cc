#include "engine/recording/trial_actors.h"

#include <algorithm>
#include <cmath>

namespace evacsim::engine {
namespace {

constexpr double kStrideM = 1.4;       // one cycle of the legs: two steps
constexpr double kWalkingSpeed = 0.8;  // m/s at which the swing is full

}  // namespace

ActorsTrack::ActorsTrack(const Pose2& start, double dt_s) : last_(start.position), dt_s_(dt_s) {}

Actors ActorsTrack::Next(const TrialStep& s) {
  const double walked = (s.human.position - last_).norm();
  last_ = s.human.position;
  phase_ = std::fmod(phase_ + 2.0 * M_PI * walked / kStrideM, 2.0 * M_PI);
  Actors a;
  a.uav = Eigen::Vector3d(s.uav[0], s.uav[1], s.uav_z);
  a.uav_yaw = s.uav[2];
  a.human_feet = Eigen::Vector3d(s.human.position.x(), s.human.position.y(), s.human_z);
  a.human_yaw = s.human.yaw;
  a.walk_phase = phase_;
  a.walking = std::clamp(walked / dt_s_ / kWalkingSpeed, 0.0, 1.0);
  return a;
}

std::vector<Actors> TrialActors(const std::vector<TrialStep>& steps, const Pose2& start,
                                double dt_s) {
  std::vector<Actors> out;
  out.reserve(steps.size());
  ActorsTrack track(start, dt_s);
  for (const TrialStep& s : steps) out.push_back(track.Next(s));
  return out;
}

int StepAt(const std::vector<TrialStep>& steps, double t_s) {
  if (steps.empty()) return -1;
  const auto it = std::lower_bound(steps.begin(), steps.end(), t_s,
                                   [](const TrialStep& s, double t) { return s.t < t; });
  return int(std::min<std::ptrdiff_t>(it - steps.begin(), steps.size() - 1));
}

}  // namespace evacsim::engine
