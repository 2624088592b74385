// One trial of a scene with its method, and the figures it is judged by
// (the paper's Sec. IV-B: success, attention rate, TMT; and ours: TMT against
// the walking time of the geodesic).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "engine/humans/uav_sight.h"
#include "engine/sim/trial.h"
#include "engine/sim/trial_setup.h"
#include "guidance/nmpc/nmpc_solver.h"

namespace evacsim::engine {

// The guide's solvers for a simulated trial: Ipopt alone, or the structured
// backend with Ipopt as its fallback. Neither has a wall-clock limit: a
// simulated run must not depend on the machine's load (same scene and seed,
// same trajectory). The iteration caps still bound every solve.
GuideSolvers MakeSimulationSolver(SolverKind kind);

// The guide (context or no-context) or the hand-off baseline, as
// setup.method says, with the person setup.person describes (MakeTrialHuman:
// `sight` is how a vision or key-file person looks).
TrialResult RunSetupTrial(const TrialSetup& setup, UavSight* sight = nullptr,
                          const StepObserver& observer = {});

struct TrialSummary {
  bool reached = false;
  bool stalled = false;  // ended early, deadlocked (TrialConfig::stall_time_s)
  double tmt_s = 0.0;
  std::optional<double> attention_rate;  // none for hand-off: no guide is watched
  int collisions = 0;
  double geodesic_m = 0.0;          // infinite if the grid has no path
  std::optional<double> tmt_ratio;  // tmt_s / (geodesic_m / speed); 1 is the limit
  double mpc_median_ms = 0.0;
  double mpc_p95_ms = 0.0;
  int steps = 0, solves = 0, fallbacks = 0, brakes = 0;
  int regrown = 0;     // solves with the current ellipse grown to hold the UAV (GuideStats)
  int held_pairs = 0;  // solves held in an ellipse of the last pair solved (GuideStats)
  int relaxed = 0;     // failed solves solved on a relaxed problem (GuideStats)
  int forward_out_of_reach = 0;  // a break's crossings brought forward out of reach (GuideStats)
  // Failed solves of the structured backend solved again by Ipopt (GuideStats);
  // always 0 with Ipopt alone.
  int solver_fallbacks = 0;
  int deadlock_breaks = 0;  // TrialResult::deadlock_breaks
};

TrialSummary Summarize(const TrialSetup& setup, const TrialResult& result);
// The summary's fields by name (null for the empty optionals).
nlohmann::ordered_json ToJson(const TrialSummary& summary);

}  // namespace evacsim::engine
