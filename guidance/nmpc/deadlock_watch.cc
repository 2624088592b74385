#include "guidance/nmpc/deadlock_watch.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace evacsim::guidance {
namespace {

void RequirePositive(const char* name, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw std::invalid_argument(std::string("deadlock ") + name + " must be finite and > 0 (got " +
                                std::to_string(v) + ")");
  }
}

}  // namespace

void DeadlockParams::Validate() const {
  RequirePositive("still_time", still_time_s);
  RequirePositive("still_radius", still_radius_m);
  RequirePositive("near", near_m);
  RequirePositive("release", release_m);
  RequirePositive("max_break", max_break_s);
}

DeadlockWatch::DeadlockWatch(const DeadlockParams& params) : params_(params) {
  params_.Validate();
}

void DeadlockWatch::Reset() {
  anchored_ = breaking_ = false;
  still_s_ = 0.0;
  breaks_ = 0;
}

void DeadlockWatch::Anchor(const Eigen::Vector2d& person, const Eigen::Vector2d& guide) {
  person_at_ = person;
  guide_at_ = guide;
  still_s_ = 0.0;
  anchored_ = true;
}

bool DeadlockWatch::Update(double dt_s, const Eigen::Vector2d& person,
                           const Eigen::Vector2d& guide) {
  if (!person.allFinite() || !guide.allFinite()) return breaking_;
  if (!anchored_) Anchor(person, guide);
  still_s_ += std::isfinite(dt_s) && dt_s > 0.0 ? dt_s : 0.0;
  if (breaking_) {
    // Over once the person walks on (the guide moves by design).
    if ((person - person_at_).norm() > params_.release_m || still_s_ >= params_.max_break_s) {
      breaking_ = false;
      Anchor(person, guide);
    }
    return breaking_;
  }
  const bool still = (person - person_at_).norm() <= params_.still_radius_m &&
                     (guide - guide_at_).norm() <= params_.still_radius_m;
  if (!still || (person - guide).norm() > params_.near_m) {
    Anchor(person, guide);
  } else if (still_s_ >= params_.still_time_s) {
    breaking_ = true;
    still_s_ = 0.0;
    ++breaks_;
  }
  return breaking_;
}

}  // namespace evacsim::guidance
