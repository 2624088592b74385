#include "engine/sim/trial.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/common/check_parameter.h"

namespace evacsim::engine {

using guidance::unicycle::State;

void TrialConfig::Validate() const {
  nmpc.Validate();
  deadlock.Validate();
  human.Validate();
  CheckParameter("guidance.lookahead", lookahead_m, lookahead_m > 0.0);
  CheckParameter("guidance.viewpoint_margin", viewpoint_margin_m, viewpoint_margin_m >= 0.0);
  CheckParameter("guidance.context_sum", context_sum, context_sum >= 0.0);
  CheckParameter("sim.dt", dt_s, dt_s > 0.0);
  CheckParameter("sim.max_time", max_time_s, max_time_s > 0.0);
  CheckParameter("exit_radius", exit_radius_m, exit_radius_m > 0.0);
  CheckParameter("sim.stall_time", stall_time_s, stall_time_s >= 0.0);
  CheckParameter("stall_radius", stall_radius_m, stall_radius_m > 0.0);
  if (tracking) tracking->Validate();
  if (!human_start.position.allFinite() || !std::isfinite(human_start.yaw)) {
    throw std::invalid_argument("start.human is not finite");
  }
  if (!uav_start.allFinite()) throw std::invalid_argument("start.uav is not finite");
  if (!exit.allFinite()) throw std::invalid_argument("goal is not finite");
}

namespace {

// Where to retract once the human is out of sight: the most recent point of
// the UAV's own trail with a clear view of the human's last known position,
// clear meaning the sight lines to points 0.3 m either side of the human are
// free too (where they are free). A point that was only just in sight (the moment sight was lost)
// would leave the pair at the edge of the occluding corner. With no such
// point, the last known position itself.
Eigen::Vector2d RejoinPoint(const World& world, const std::vector<Eigen::Vector2d>& trail,
                            const Eigen::Vector2d& human) {
  constexpr double kMargin = 0.3;
  for (auto it = trail.rbegin(); it != trail.rend(); ++it) {
    const Eigen::Vector2d d = human - *it;
    if (d.norm() < 1e-6) return *it;
    const Eigen::Vector2d side = Eigen::Vector2d(-d.y(), d.x()).normalized() * kMargin;
    auto clear = [&](const Eigen::Vector2d& q) {
      return !world.IsFree(q) || world.UavSeesPerson(*it, q);  // a wall beside is no test
    };
    if (world.UavSeesPerson(*it, human) && clear(human + side) && clear(human - side)) {
      return *it;
    }
  }
  return human;
}

// How far the view from `from` along `yaw` is clear, up to max_m, less
// margin_m (never below 0). Sight along one ray is monotone, so bisection
// finds the first wall to within a centimetre.
double SightReach(const World& world, const Eigen::Vector2d& from, double yaw, double max_m,
                  double margin_m) {
  const Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw));
  const double full = max_m + margin_m;
  if (world.LineOfSight(from, from + full * dir)) return max_m;
  double lo = 0.0, hi = full;
  while (hi - lo > 0.01) {
    const double mid = 0.5 * (lo + hi);
    (world.LineOfSight(from, from + mid * dir) ? lo : hi) = mid;
  }
  return std::max(0.0, lo - margin_m);
}

// How far along the route ahead of the person TrialConfig::viewpoint_ahead
// looks for its direction: about one corridor width beyond the person.
constexpr double kAheadM = 3.0;

// The yaw from `from` to the point `ahead_m` on along `path` past the path's
// point nearest to `from`; nullopt if the path ends within 1e-6 m.
std::optional<double> PathYawAhead(const std::vector<Eigen::Vector2d>& path,
                                   const Eigen::Vector2d& from, double ahead_m) {
  size_t best_seg = 0;
  double best_t = 0.0, best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d d = path[i + 1] - path[i];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((from - path[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (path[i] + t * d - from).norm();
    if (dist < best_d) best_d = dist, best_seg = i, best_t = t;
  }
  double left = ahead_m;
  Eigen::Vector2d p = path[best_seg] + best_t * (path[best_seg + 1] - path[best_seg]);
  for (size_t i = best_seg + 1; i < path.size() && left > 0.0; ++i) {
    const double len = (path[i] - p).norm();
    if (len >= left) {
      p += (path[i] - p) * (left / len);
      left = 0.0;
    } else {
      p = path[i];
      left -= len;
    }
  }
  const Eigen::Vector2d d = p - from;
  if (d.norm() < 1e-6) return std::nullopt;
  return Heading(d);
}

// What the guide knows of the two positions at time t: the pose source's, or
// with no source the truth itself.
TrackedPoses Known(std::optional<PoseTracker>& tracker, double t, const Pose2& human,
                   const State& uav) {
  if (!tracker) return TrackedPoses{human, uav.head<2>()};
  return tracker->Observe(t, human, uav.head<2>());
}

}  // namespace

TrialResult RunTrial(const World& world, const guidance::Route& route, const TrialConfig& config,
                     GuideSolvers solvers, const StepObserver& observer) {
  config.Validate();
  ConeHuman human(config.human, config.human_start, world);
  return RunTrial(world, route, config, std::move(solvers), human, observer);
}

TrialResult RunTrial(const World& world, const guidance::Route& route, const TrialConfig& config,
                     GuideSolvers solvers, Human& human, const StepObserver& observer) {
  config.Validate();
  guidance::Guide guide(config.nmpc, std::move(solvers.primary), std::move(solvers.fallback));
  guide.set_warm_start(config.warm_start);
  guidance::RouteFollower follower(route, config.lookahead_m, config.nmpc.viewpoint_distance);

  TrialResult result;
  const int max_steps = static_cast<int>(std::ceil(config.max_time_s / config.dt_s));
  result.steps.reserve(max_steps + 1);
  State uav = config.uav_start;
  // The physics, sight, attention and the end run on the true poses; the
  // guide plans from `known`, what the pose source gives (TrialConfig::tracking).
  std::optional<PoseTracker> tracker;
  if (config.tracking) tracker.emplace(*config.tracking, config.seed);
  TrackedPoses known = Known(tracker, 0.0, human.pose(), uav);
  Pose2 last_seen = known.human;  // the pair starts together
  guidance::NmpcInput input;
  input.context_sum = config.context_sum;
  std::vector<Eigen::Vector2d> trail;  // UAV positions that had sight of the human
  trail.reserve(max_steps);
  int visible_steps = 0;
  std::vector<Eigen::Vector2d> path = {config.uav_start.head<2>()};
  path.insert(path.end(), route.waypoints.begin(), route.waypoints.end());
  guidance::DeadlockWatch watch(config.deadlock);
  Eigen::Vector2d still_at = human.pose().position;  // where the human last settled
  double still_since = 0.0;

  for (int i = 0; i < max_steps; ++i) {
    TrialStep step;
    step.t = i * config.dt_s;
    // 1. Observe: the UAV sees the human with a clear line of sight, and
    // then knows their pose as the source gives it.
    step.uav_sees_human = world.UavSeesPerson(uav.head<2>(), human.pose().position);
    if (step.uav_sees_human) {
      last_seen = known.human;
      trail.push_back(known.uav);
    } else if (!input.human_lost) {
      input.rejoin_point = RejoinPoint(world, trail, last_seen.position);
    }
    // 2. Plan, from the UAV's position as the source gives it; its heading,
    // speed and turn rate stay true (the paper gives the LPS error of
    // positions only).
    input.initial = uav;
    input.initial.head<2>() = known.uav;
    if (config.context_at) input.context_sum = config.context_at(known.uav);
    input.human = last_seen.position;
    input.human_yaw = last_seen.yaw;
    input.human_lost = !step.uav_sees_human;
    if (config.viewpoint_ahead) {
      const std::optional<double> ahead = PathYawAhead(path, last_seen.position, kAheadM);
      if (ahead && std::cos(*ahead - last_seen.yaw) < 0.0) input.human_yaw = *ahead;
    }
    input.viewpoint_reach = SightReach(world, last_seen.position, input.human_yaw,
                                       config.nmpc.viewpoint_distance, config.viewpoint_margin_m);
    input.breaking_deadlock =
        config.break_deadlocks && watch.Update(config.dt_s, last_seen.position, known.uav);
    if (input.breaking_deadlock && input.human_lost) input.rejoin_point = last_seen.position;
    follower.Update(known.uav, &input);
    const guidance::GuideCommand& cmd = guide.Step(input, config.dt_s);
    step.leg = follower.leg();
    step.status = cmd.status;
    step.source = cmd.source;
    step.iterations = guide.last_solve().iterations;
    step.solve_ms = guide.last_solve().solve_ms;
    // 3. Fly the plan's first-order hold over the period.
    uav = guidance::unicycle::Rk4Step(uav, guide.ControlAt(0.0), guide.ControlAt(config.dt_s),
                                      config.dt_s);
    // 4. The human reacts to what it sees.
    human.Step(Pose2{uav.head<2>(), uav[2]}, config.dt_s);
    // 5. Metrics.
    step.human = human.pose();
    step.uav = uav;
    step.human_z = world.FloorHeight(step.human.position);
    step.uav_z = world.UavHeight();
    step.visible = human.saw_agent();
    step.collision = world.UavCollides(uav.head<2>());
    known = Known(tracker, (i + 1) * config.dt_s, step.human, uav);
    if (tracker) step.tracked = known;
    visible_steps += step.visible ? 1 : 0;
    result.collisions += step.collision ? 1 : 0;
    result.steps.push_back(step);
    bool stop = false;  // after the step's own ending: a step at the exit has reached it
    try {
      if (observer) observer(guide, step);
    } catch (const StopTrial&) {
      stop = true;
    }
    if ((human.pose().position - config.exit).norm() <= config.exit_radius_m) {
      result.reached = true;
      break;
    }
    const double now = (i + 1) * config.dt_s;
    if ((human.pose().position - still_at).norm() > config.stall_radius_m) {
      still_at = human.pose().position;
      still_since = now;
    } else if (config.stall_time_s > 0.0 && now - still_since >= config.stall_time_s) {
      result.stalled = true;
      break;
    }
    if (stop) {
      result.stopped = true;
      break;
    }
  }
  result.tmt_s = static_cast<double>(result.steps.size()) * config.dt_s;
  result.attention_rate =
      result.steps.empty() ? 0.0 : static_cast<double>(visible_steps) / result.steps.size();
  result.guide = guide.stats();
  result.deadlock_breaks = watch.breaks();
  return result;
}

}  // namespace evacsim::engine
