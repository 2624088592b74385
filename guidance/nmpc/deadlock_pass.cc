#include "guidance/nmpc/deadlock_pass.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "guidance/mapping/path_position.h"

namespace evacsim::guidance {
namespace {

void Require(const char* name, double v, bool ok) {
  if (!std::isfinite(v) || !ok) {
    throw std::invalid_argument(std::string("deadlock pass ") + name + " is invalid (got " +
                                std::to_string(v) + ")");
  }
}

}  // namespace

void DeadlockPassParams::Validate() const {
  Require("still_time", still_time_s, still_time_s > 0.0);
  Require("still_radius", still_radius_m, still_radius_m > 0.0);
  Require("near", near_m, near_m > 0.0);
  Require("lead", lead_m, lead_m > 0.0);
  Require("max_time", max_time_s, max_time_s > 0.0);
}

DeadlockPass::DeadlockPass(const DeadlockPassParams& params, std::vector<Eigen::Vector2d> path)
    : params_(params), path_(std::move(path)) {
  params_.Validate();
  if (path_.size() < 2) throw std::invalid_argument("deadlock pass: the path needs two points");
}

bool DeadlockPass::Update(double t, const Eigen::Vector2d& person, const Eigen::Vector2d& guide) {
  const bool moved = (person - still_at_).norm() > params_.still_radius_m;
  if (moved) {
    still_at_ = person;
    still_since_ = t;
  }
  if (passing_ && (moved || t - pass_began_ >= params_.max_time_s)) {
    passing_ = false;
    still_since_ = t;  // a fresh wait before another pass
  } else if (!passing_ && t - still_since_ >= params_.still_time_s &&
             (guide - person).norm() <= params_.near_m) {
    passing_ = true;
    pass_began_ = t;
    ++passes_;
  }
  if (passing_) {
    viewpoint_ = PointAlongPath(path_, NearestOnPath(path_, person).arc_m + params_.lead_m);
  }
  return passing_;
}

}  // namespace evacsim::guidance
