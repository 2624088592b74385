#include "guidance/route_follower.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace evacsim::guidance {

RouteFollower::RouteFollower(Route route, double lookahead_m)
    : route_(std::move(route)), lookahead_m_(lookahead_m) {
  if (route_.ellipses.empty()) throw std::invalid_argument("route has no ellipse");
  if (route_.waypoints.size() != route_.ellipses.size()) {
    throw std::invalid_argument("route needs one waypoint per ellipse");
  }
  if (!(lookahead_m_ > 0.0) || !std::isfinite(lookahead_m_)) {
    throw std::invalid_argument("route lookahead must be > 0");
  }
  for (size_t i = 0; i < route_.ellipses.size(); ++i) {
    ValidateEllipse(route_.ellipses[i], "route ellipse " + std::to_string(i));
    if (!route_.waypoints[i].allFinite()) {
      throw std::invalid_argument("route waypoint " + std::to_string(i) + " is not finite");
    }
  }
}

void RouteFollower::Update(const Eigen::Vector2d& agent, NmpcInput* input) {
  while (leg_ + 1 < legs() && route_.ellipses[leg_ + 1].Contains(agent)) ++leg_;
  input->current = route_.ellipses[leg_];
  input->next = route_.ellipses[std::min(leg_ + 1, legs() - 1)];
  const Eigen::Vector2d to_goal = route_.waypoints[leg_] - agent;
  const double dist = to_goal.norm();
  input->goal = dist > lookahead_m_ ? Eigen::Vector2d(agent + to_goal * (lookahead_m_ / dist))
                                    : route_.waypoints[leg_];
}

}  // namespace evacsim::guidance
