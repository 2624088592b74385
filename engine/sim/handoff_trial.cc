#include "engine/sim/handoff_trial.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace evacsim::engine {

void HandoffConfig::Validate() const {
  auto check = [](const char* name, double v, bool ok) {
    if (!std::isfinite(v) || !ok) {
      throw std::invalid_argument(std::string("hand-off ") + name + " is invalid (got " +
                                  std::to_string(v) + ")");
    }
  };
  check("speed", speed_mps, speed_mps > 0.0);
  check("noise_sigma", noise_sigma_m, noise_sigma_m >= 0.0);
  check("checkpoint_spacing", checkpoint_spacing_m, checkpoint_spacing_m > 0.0);
  check("checkpoint_radius", checkpoint_radius_m, checkpoint_radius_m > 0.0);
  check("dt", dt_s, dt_s > 0.0);
  check("max_time", max_time_s, max_time_s > 0.0);
  check("exit_radius", exit_radius_m, exit_radius_m > 0.0);
}

namespace {

// Points every `spacing` metres along the polyline, and its last point.
std::vector<Eigen::Vector2d> Checkpoints(const std::vector<Eigen::Vector2d>& path, double spacing) {
  std::vector<Eigen::Vector2d> out;
  double carry = 0.0;  // distance along the current segment to the next checkpoint
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d d = path[i + 1] - path[i];
    const double len = d.norm();
    double s = spacing - carry;
    for (; s < len; s += spacing) out.push_back(path[i] + d * (s / len));
    carry = len - (s - spacing);
  }
  out.push_back(path.back());
  return out;
}

}  // namespace

TrialResult RunHandoffTrial(const World& world, const std::vector<Eigen::Vector2d>& path,
                            const HandoffConfig& config) {
  config.Validate();
  if (path.size() < 2) throw std::invalid_argument("hand-off path needs a start and an exit");
  for (const Eigen::Vector2d& p : path) {
    if (!p.allFinite()) throw std::invalid_argument("hand-off path has a non-finite point");
  }
  const std::vector<Eigen::Vector2d> checkpoints = Checkpoints(path, config.checkpoint_spacing_m);
  const Eigen::Vector2d exit = path.back();
  std::mt19937_64 rng(config.seed);
  std::normal_distribution<double> noise(0.0, config.noise_sigma_m);

  TrialResult result;
  const int max_steps = static_cast<int>(std::ceil(config.max_time_s / config.dt_s));
  result.steps.reserve(max_steps);
  Pose2 human{path.front(), 0.0};
  size_t next = 0;
  for (int i = 0; i < max_steps; ++i) {
    while (next + 1 < checkpoints.size() &&
           (checkpoints[next] - human.position).norm() <= config.checkpoint_radius_m) {
      ++next;
    }
    const Eigen::Vector2d to = checkpoints[next] - human.position;
    const double dist = to.norm();
    Eigen::Vector2d step = Eigen::Vector2d::Zero();
    if (dist > 1e-9) {
      step = to * (std::min(config.speed_mps * config.dt_s, dist) / dist);
      human.yaw = std::atan2(to.y(), to.x());
    }
    // Both noise draws are made every step, so the stream does not depend on
    // which steps were blocked.
    const Eigen::Vector2d jitter(noise(rng), noise(rng));
    if (world.IsFree(human.position + step)) human.position += step;
    if (world.IsFree(human.position + jitter)) human.position += jitter;
    TrialStep s;
    s.t = i * config.dt_s;
    s.human = human;
    s.leg = static_cast<int>(next);
    result.steps.push_back(s);
    if ((human.position - exit).norm() <= config.exit_radius_m) {
      result.reached = true;
      break;
    }
  }
  result.tmt_s = static_cast<double>(result.steps.size()) * config.dt_s;
  return result;
}

}  // namespace evacsim::engine
