#include "guidance/route_follower.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace evacsim::guidance {

RouteFollower::RouteFollower(Route route, double lookahead_m, double viewpoint_distance_m)
    : route_(std::move(route)),
      lookahead_m_(lookahead_m),
      viewpoint_distance_m_(viewpoint_distance_m) {
  if (route_.ellipses.empty()) throw std::invalid_argument("route has no ellipse");
  if (route_.waypoints.size() != route_.ellipses.size()) {
    throw std::invalid_argument("route needs one waypoint per ellipse");
  }
  if (!(lookahead_m_ > 0.0) || !std::isfinite(lookahead_m_)) {
    throw std::invalid_argument("route lookahead must be > 0");
  }
  if (!(viewpoint_distance_m_ >= 0.0) || !std::isfinite(viewpoint_distance_m_)) {
    throw std::invalid_argument("route viewpoint distance must be >= 0");
  }
  for (size_t i = 0; i < route_.ellipses.size(); ++i) {
    ValidateEllipse(route_.ellipses[i], "route ellipse " + std::to_string(i));
    if (!route_.waypoints[i].allFinite()) {
      throw std::invalid_argument("route waypoint " + std::to_string(i) + " is not finite");
    }
  }
}

void RouteFollower::Update(const Eigen::Vector2d& agent, NmpcInput* input) {
  const auto& e = route_.ellipses;
  Eigen::Vector2d target;
  if (input->human_lost) {
    const Eigen::Vector2d& rejoin = input->rejoin_point;
    while (leg_ > 0 && (!e[leg_].Contains(rejoin) || !e[leg_].Contains(agent)) &&
           e[leg_ - 1].Contains(agent)) {
      --leg_;
    }
    const bool here = leg_ == 0 || e[leg_].Contains(rejoin);
    target = here ? rejoin : route_.waypoints[leg_ - 1];
    input->next = e[std::max(leg_ - 1, 0)];
  } else {
    const Eigen::Vector2d view = ViewpointOf(*input, viewpoint_distance_m_);
    // The viewpoint is in ellipse i and in neither i + 1 nor i + 2.
    const auto behind_pair = [&](int i) {
      return e[i].Contains(view) && !e[i + 1].Contains(view) &&
             !(i + 2 < legs() && e[i + 2].Contains(view));
    };
    // The agent must stay inside the current ellipse (the NMPC holds the
    // first stretch of the horizon there), so a leg it has left is not held.
    while (leg_ + 1 < legs() && e[leg_ + 1].Contains(agent) &&
           (!behind_pair(leg_) || !e[leg_].Contains(agent))) {
      ++leg_;
    }
    while (leg_ > 0 && e[leg_ - 1].Contains(agent) && behind_pair(leg_ - 1)) --leg_;
    target = route_.waypoints[leg_];
    input->next = e[std::min(leg_ + 1, legs() - 1)];
  }
  input->current = e[leg_];
  const Eigen::Vector2d to_goal = target - agent;
  const double dist = to_goal.norm();
  input->goal =
      dist > lookahead_m_ ? Eigen::Vector2d(agent + to_goal * (lookahead_m_ / dist)) : target;
}

}  // namespace evacsim::guidance
