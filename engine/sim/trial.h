// One closed-loop guided evacuation in a 2D world: each control period the
// UAV observes, the guide plans, the UAV flies, the human reacts, and the
// metrics take the step (DESIGN.md, "The trial loop").
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "engine/common/pose2.h"
#include "engine/humans/cone_human.h"
#include "engine/humans/human.h"
#include "engine/sim/pose_tracking.h"
#include "engine/sim/solver_kind.h"
#include "engine/world/world.h"
#include "guidance/nmpc/deadlock_watch.h"
#include "guidance/nmpc/guide.h"
#include "guidance/nmpc/route_follower.h"

namespace evacsim::engine {

struct TrialConfig {
  guidance::NmpcParams nmpc;
  double lookahead_m = 3.0;  // sequential goal distance (RouteFollower)
  // The viewpoint stays this far short of the first wall on the human's
  // sight ray (NmpcInput::viewpoint_reach): the UAV radius plus room to hover.
  double viewpoint_margin_m = 0.5;
  // Ours: while the person faces back along the route (more than 90 degrees
  // from the way ahead), the viewpoint is placed along the way ahead instead
  // of along the person's heading (Eq. 1). The person faces the UAV, so a UAV
  // that is behind the person (a start on the wrong side, or after it fell
  // back at a corner) holds the person's gaze where it is: the viewpoint pull
  // keeps it there and the person, within 1 m of it, never walks. Off: the
  // paper's Eq. 1 throughout.
  bool viewpoint_ahead = true;
  // Ours (guidance::DeadlockWatch): a guide and a person who have stood
  // still together break the deadlock (NmpcInput::breaking_deadlock; a lost
  // person is sought where they were last seen). Off: the paper's guide.
  bool break_deadlocks = true;
  guidance::DeadlockParams deadlock;
  double context_sum = 0.0;  // sum of P_context in range, when context_at is not set
  // The sum of P_context of the turning points within R of a UAV position
  // (guidance::OfflineMap::ContextSum), evaluated every step; unset: context_sum.
  std::function<double(const Eigen::Vector2d&)> context_at;
  ConeHumanParams human;
  Pose2 human_start;
  guidance::unicycle::State uav_start = guidance::unicycle::State::Zero();
  Eigen::Vector2d exit = Eigen::Vector2d::Zero();
  double dt_s = 0.1;
  double max_time_s = 300.0;
  double exit_radius_m = 1.0;  // TMT ends when the human is this close to the exit
  // A trial whose human has stayed within stall_radius_m of one point for
  // stall_time_s ends there, failed and marked stalled: a pair that has
  // stood still for minutes is deadlocked, and simulating it on to max_time
  // only costs time (a stalled trial was most of a sweep's wall time).
  // 0: run to max_time.
  double stall_time_s = 120.0;
  double stall_radius_m = 0.5;
  std::uint64_t seed = 0;
  // The pose source (PoseTracker, drawing from `seed`): the guide plans from,
  // and the steps record, the positions it gives. Unset: the true poses.
  std::optional<PoseTrackingParams> tracking;
  bool warm_start = true;
  // The backend RunSetupTrial builds (MakeSimulationSolver); RunTrial itself
  // flies the solvers it is given.
  SolverKind solver = kDefaultSolver;

  void Validate() const;  // throws std::invalid_argument naming the field
};

struct TrialStep {
  double t = 0.0;
  Pose2 human;
  guidance::unicycle::State uav = guidance::unicycle::State::Zero();
  double human_z = 0.0;  // the floor under the person (World::FloorHeight)
  double uav_z = 0.0;    // World::UavHeight
  bool visible = false;  // the human sees the UAV (attention)
  bool uav_sees_human = false;
  int leg = 0;  // route leg, i.e. the sequential goal index
  guidance::SolveStatus status = guidance::SolveStatus::kSolverError;
  guidance::CommandSource source = guidance::CommandSource::kBrake;
  int iterations = 0;
  double solve_ms = 0.0;
  bool collision = false;
  // With TrialConfig::tracking: the pose source's positions at the end of
  // the step, which the next step plans from.
  std::optional<TrackedPoses> tracked;
};

struct TrialResult {
  bool reached = false;
  bool stalled = false;         // ended early: the human stood still for stall_time_s
  bool stopped = false;         // ended early: the observer threw StopTrial
  double tmt_s = 0.0;           // time until the human is within exit_radius (or the end)
  double attention_rate = 0.0;  // fraction of steps in which the human sees the UAV
  int collisions = 0;           // steps with the UAV centre outside free space
  int deadlock_breaks = 0;      // deadlocks the guide set out to break (DeadlockWatch)
  guidance::GuideStats guide;
  std::vector<TrialStep> steps;
};

// Called after each step with the guide that planned it (for benchmarks).
using StepObserver = std::function<void(const guidance::Guide&, const TrialStep&)>;

// Thrown by a StepObserver to end the trial after the step it was shown (a
// person playing it quit): RunTrial returns the steps so far, as stopped.
struct StopTrial : std::exception {
  const char* what() const noexcept override { return "the trial was stopped"; }
};

// The guide's solver and, optionally, the one that solves again what it
// fails (guidance::Guide). A lone solver converts to it.
struct GuideSolvers {
  GuideSolvers(std::unique_ptr<guidance::NmpcSolver> primary_solver,
               std::unique_ptr<guidance::NmpcSolver> fallback_solver = nullptr)
      : primary(std::move(primary_solver)), fallback(std::move(fallback_solver)) {}
  std::unique_ptr<guidance::NmpcSolver> primary;
  std::unique_ptr<guidance::NmpcSolver> fallback;  // may be null
};

// Guides `human` along `route` until the person is within exit_radius_m of
// the exit, stalls, or max_time_s passes. The loop knows the person only
// through the Human interface; config.human and config.human_start are not
// read here (they make the cone human of the overload below).
TrialResult RunTrial(const World& world, const guidance::Route& route, const TrialConfig& config,
                     GuideSolvers solvers, Human& human, const StepObserver& observer = {});
// The same with the paper's cone human, made from config.human and
// config.human_start.
TrialResult RunTrial(const World& world, const guidance::Route& route, const TrialConfig& config,
                     GuideSolvers solvers, const StepObserver& observer = {});

}  // namespace evacsim::engine
