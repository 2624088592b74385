#include "engine/trial.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace evacsim::engine {

using guidance::unicycle::State;

void TrialConfig::Validate() const {
  nmpc.Validate();
  human.Validate();
  auto check = [](const char* name, double v, bool ok) {
    if (!std::isfinite(v) || !ok) {
      throw std::invalid_argument(std::string(name) + " is invalid (got " + std::to_string(v) +
                                  ")");
    }
  };
  check("guidance.lookahead", lookahead_m, lookahead_m > 0.0);
  check("guidance.viewpoint_margin", viewpoint_margin_m, viewpoint_margin_m >= 0.0);
  check("guidance.context_sum", context_sum, context_sum >= 0.0);
  check("sim.dt", dt_s, dt_s > 0.0);
  check("sim.max_time", max_time_s, max_time_s > 0.0);
  check("exit_radius", exit_radius_m, exit_radius_m > 0.0);
  check("sim.stall_time", stall_time_s, stall_time_s >= 0.0);
  check("stall_radius", stall_radius_m, stall_radius_m > 0.0);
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
      return !world.IsFree(q) || world.LineOfSight(*it, q);  // a wall beside is no test
    };
    if (world.LineOfSight(*it, human) && clear(human + side) && clear(human - side)) {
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

}  // namespace

TrialResult RunTrial(const World& world, const guidance::Route& route, const TrialConfig& config,
                     std::unique_ptr<guidance::NmpcSolver> solver, const StepObserver& observer) {
  config.Validate();
  guidance::Guide guide(config.nmpc, std::move(solver));
  guide.set_warm_start(config.warm_start);
  guidance::RouteFollower follower(route, config.lookahead_m, config.nmpc.viewpoint_distance);
  ConeHuman human(config.human, config.human_start);
  const auto los = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return world.LineOfSight(a, b);
  };
  const auto free = [&](const Eigen::Vector2d& p) { return world.IsFree(p); };

  TrialResult result;
  const int max_steps = static_cast<int>(std::ceil(config.max_time_s / config.dt_s));
  result.steps.reserve(max_steps + 1);
  State uav = config.uav_start;
  Pose2 last_seen = config.human_start;  // the pair starts together
  guidance::NmpcInput input;
  input.context_sum = config.context_sum;
  std::vector<Eigen::Vector2d> trail;  // UAV positions that had sight of the human
  trail.reserve(max_steps);
  int visible_steps = 0;
  Eigen::Vector2d still_at = config.human_start.position;  // where the human last settled
  double still_since = 0.0;

  for (int i = 0; i < max_steps; ++i) {
    TrialStep step;
    step.t = i * config.dt_s;
    // 1. Observe: the UAV sees the human with a clear line of sight.
    step.uav_sees_human = los(uav.head<2>(), human.pose().position);
    if (step.uav_sees_human) {
      last_seen = human.pose();
      trail.push_back(uav.head<2>());
    } else if (!input.human_lost) {
      input.rejoin_point = RejoinPoint(world, trail, last_seen.position);
    }
    // 2. Plan.
    input.initial = uav;
    if (config.context_at) input.context_sum = config.context_at(uav.head<2>());
    input.human = last_seen.position;
    input.human_yaw = last_seen.yaw;
    input.human_lost = !step.uav_sees_human;
    input.viewpoint_reach = SightReach(world, last_seen.position, last_seen.yaw,
                                       config.nmpc.viewpoint_distance, config.viewpoint_margin_m);
    follower.Update(uav.head<2>(), &input);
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
    human.Step(uav.head<2>(), los, free, config.dt_s);
    // 5. Metrics.
    step.human = human.pose();
    step.uav = uav;
    step.visible = human.saw_agent();
    step.collision = world.UavCollides(uav.head<2>());
    visible_steps += step.visible ? 1 : 0;
    result.collisions += step.collision ? 1 : 0;
    result.steps.push_back(step);
    if (observer) observer(guide, step);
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
  }
  result.tmt_s = static_cast<double>(result.steps.size()) * config.dt_s;
  result.attention_rate =
      result.steps.empty() ? 0.0 : static_cast<double>(visible_steps) / result.steps.size();
  result.guide = guide.stats();
  return result;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(q, 0.0, 1.0) * (v.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

double Median(std::vector<double> v) {
  return Percentile(std::move(v), 0.5);
}

}  // namespace evacsim::engine
