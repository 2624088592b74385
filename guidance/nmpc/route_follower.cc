#include "guidance/nmpc/route_follower.h"

#include <algorithm>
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

namespace {
// An agent this far outside an ellipse (in level) counts as inside: the NMPC
// meets its ellipse constraints to Ipopt's tolerance, and an agent pressed
// against the boundary of the next ellipse sits just outside it in floating
// point, where a strict test would never move the leg on.
constexpr double kOnBoundary = 1e-3;

// Whether the straight way from `from` to `to` goes from the current ellipse
// into the next through their overlap, seen at one sample at least: a gap
// between the two narrower than the sampling would otherwise pass, and a goal
// beyond it pins the agent at the current ellipse's edge (the NMPC only
// switches ellipses in the overlap).
bool WayThroughOverlap(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                       const Ellipse& current, const Ellipse& next) {
  const int samples = int(std::ceil((to - from).norm() / 0.05));
  bool crossed = false;  // a sample in both has been seen
  for (int i = 1; i <= samples; ++i) {
    const Eigen::Vector2d p = from + (to - from) * (double(i) / samples);
    const bool in_current = current.Contains(p), in_next = next.Contains(p);
    if (in_current && in_next) {
      crossed = true;
      continue;
    }
    // In the current ellipse only before the overlap, in the next only after.
    const bool on_the_way = in_next ? crossed : in_current && !crossed;
    if (!on_the_way) return false;
  }
  return true;
}

}  // namespace

void RouteFollower::Update(const Eigen::Vector2d& agent, NmpcInput* input) {
  const Eigen::Vector2d target = input->human_lost ? Retract(agent, input) : Lead(agent, input);
  input->current = route_.ellipses[leg_];
  PlaceGoal(agent, target, input);
}

// While the human is lost: the leg steps back while the agent is inside the
// previous ellipse and the current one does not hold both the agent and the
// rejoin point; the target is that point once the current ellipse holds it.
Eigen::Vector2d RouteFollower::Retract(const Eigen::Vector2d& agent, NmpcInput* input) {
  const auto& e = route_.ellipses;
  const Eigen::Vector2d& rejoin = input->rejoin_point;
  while (leg_ > 0 && (!e[leg_].Contains(rejoin) || !e[leg_].Contains(agent, kOnBoundary)) &&
         e[leg_ - 1].Contains(agent, kOnBoundary)) {
    --leg_;
  }
  const bool here = leg_ == 0 || e[leg_].Contains(rejoin);
  input->next = e[std::max(leg_ - 1, 0)];
  return here ? rejoin : route_.waypoints[leg_ - 1];
}

// While leading: the leg moves on and back so that the pair offered holds
// the viewpoint where it can; the target is the leg's waypoint.
Eigen::Vector2d RouteFollower::Lead(const Eigen::Vector2d& agent, NmpcInput* input) {
  const auto& e = route_.ellipses;
  const Eigen::Vector2d view = ViewpointOf(*input, viewpoint_distance_m_);
  // The viewpoint is in ellipse i and in neither i + 1 nor i + 2.
  const auto behind_pair = [&](int i) {
    return e[i].Contains(view) && !e[i + 1].Contains(view) &&
           !(i + 2 < legs() && e[i + 2].Contains(view));
  };
  // The agent must stay inside the current ellipse (the NMPC holds the
  // first stretch of the horizon there), so a leg it has left is not held.
  while (leg_ + 1 < legs() && e[leg_ + 1].Contains(agent, kOnBoundary) &&
         (!behind_pair(leg_) || !e[leg_].Contains(agent, kOnBoundary))) {
    ++leg_;
  }
  while (leg_ > 0 && e[leg_ - 1].Contains(agent, kOnBoundary) && behind_pair(leg_ - 1)) --leg_;
  input->next = e[std::min(leg_ + 1, legs() - 1)];
  return route_.waypoints[leg_];
}

void RouteFollower::PlaceGoal(const Eigen::Vector2d& agent, const Eigen::Vector2d& target,
                              NmpcInput* input) const {
  const Eigen::Vector2d to_target = target - agent;
  const double dist = to_target.norm();
  if (input->human_lost || dist > lookahead_m_) {
    input->goal =
        dist > lookahead_m_ ? Eigen::Vector2d(agent + to_target * (lookahead_m_ / dist)) : target;
    return;
  }
  // Leading: the goal is lookahead_m along the route, on past a nearer
  // waypoint into the next leg (whose segment lies in the next ellipse), as
  // far as the straight way there stays inside the two ellipses. A goal at a
  // near waypoint (often where the person already stands) balances the
  // viewpoint pull with the UAV short of the next ellipse, within the
  // person's stop distance; a goal whose straight way leaves the ellipses
  // pins the UAV against the current one's boundary away from the overlap.
  input->goal = target;
  if (leg_ + 1 >= legs()) return;
  const Eigen::Vector2d step = route_.waypoints[leg_ + 1] - target;
  const double len = step.norm();
  if (len < 1e-9) return;
  const double reach = std::min(len, lookahead_m_ - dist);
  // The farthest of ten points along the next leg, up to reach.
  for (int k = 10; k >= 1; --k) {
    const Eigen::Vector2d carrot = target + step * (reach * k / 10.0 / len);
    if (WayThroughOverlap(agent, carrot, input->current, input->next)) {
      input->goal = carrot;
      return;
    }
  }
}

}  // namespace evacsim::guidance
