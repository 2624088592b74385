// Follows a route through the ellipse map leg by leg and hands the NMPC the
// only two ellipses it sees (current and next) and the sequential goal.
#pragma once

#include <Eigen/Core>

#include "guidance/mapping/ellipse.h"
#include "guidance/mapping/route.h"
#include "guidance/nmpc/nmpc_problem.h"

namespace evacsim::guidance {

class RouteFollower {
 public:
  // lookahead_m: the sequential goal is held at most this far from the agent.
  // A goal tens of metres away makes d_goal so large that leaving the
  // viewpoint becomes cheaper than leading (DESIGN.md, "The pitfall of the
  // cost, and the sequential goal"); a near goal keeps the pull toward the
  // exit comparable to the pull to the human.
  // viewpoint_distance_m: r of the NMPC, to place the viewpoint (ViewpointOf).
  // Throws std::invalid_argument on an empty or inconsistent route.
  RouteFollower(Route route, double lookahead_m, double viewpoint_distance_m);

  // Moves on to the next leg once the agent is inside the next ellipse, then
  // fills input->current, next and goal. The goal is lookahead_m ahead along
  // the route: toward the leg's waypoint, and on past a nearer one into the
  // next leg as far as the straight way there passes through the overlap of
  // the two ellipses. The pair of ellipses offered must hold the viewpoint
  // where it can: the leg does not move on while the viewpoint is only in the
  // current ellipse, and steps back (with the agent inside the previous
  // ellipse) when the viewpoint is only there. Without this, a person lagging
  // at an inner corner and facing back along the route leaves the agent
  // pinned at the far ellipse's edge, within the person's stop distance, with
  // no way to reach the viewpoint. While input->human_lost, the agent retracts
  // to input->rejoin_point, behind it on the route: the goal is that point
  // once it is in the current ellipse, and until then the waypoint shared
  // with the previous ellipse, which is offered as the next one; the leg
  // steps back once the agent is inside the previous ellipse.
  void Update(const Eigen::Vector2d& agent, NmpcInput* input);

  int leg() const { return leg_; }
  int legs() const { return static_cast<int>(route_.ellipses.size()); }
  const Route& route() const { return route_; }

 private:
  // The steps of Update: the leg and input->next, returning the target, for
  // a lost human and for leading; then input->goal toward the target.
  Eigen::Vector2d Retract(const Eigen::Vector2d& agent, NmpcInput* input);
  Eigen::Vector2d Lead(const Eigen::Vector2d& agent, NmpcInput* input);
  void PlaceGoal(const Eigen::Vector2d& agent, const Eigen::Vector2d& target,
                 NmpcInput* input) const;

  Route route_;
  double lookahead_m_;
  double viewpoint_distance_m_;
  int leg_ = 0;
};

}  // namespace evacsim::guidance
