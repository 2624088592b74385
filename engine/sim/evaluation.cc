#include "engine/sim/evaluation.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "engine/common/statistics.h"
#include "engine/sim/failed_solve_recorder.h"
#include "engine/sim/trial_human.h"
#include "guidance/solvers/interior_point_solver.h"
#include "guidance/solvers/ipopt_solver.h"

namespace evacsim::engine {

namespace {

std::unique_ptr<guidance::NmpcSolver> SimulationIpopt() {
  guidance::IpoptSettings settings;
  settings.max_wall_s = std::numeric_limits<double>::infinity();
  return guidance::MakeIpoptSolver(settings);
}

}  // namespace

GuideSolvers MakeSimulationSolver(SolverKind kind) {
  if (kind == SolverKind::kIpopt) return GuideSolvers(SimulationIpopt());
  guidance::StructuredSettings settings;
  settings.max_wall_s = std::numeric_limits<double>::infinity();
  auto structured = guidance::MakeStructuredSolver(settings);
  if (const char* path = std::getenv(kRecordFailedSolvesVariable)) {
    structured = RecordFailedSolves(std::move(structured), path);
  }
  return GuideSolvers(std::move(structured), SimulationIpopt());
}

TrialResult RunSetupTrial(const TrialSetup& setup, UavSight* sight, const StepObserver& observer) {
  if (setup.method != GuidanceMethod::kHandoff) {
    TrialHuman person = MakeTrialHuman(setup, sight);
    return RunTrial(*setup.world, setup.route, setup.config,
                    MakeSimulationSolver(setup.config.solver), *person.human, observer);
  }
  return RunHandoffTrial(*setup.world, setup.human_path, setup.handoff);
}

TrialSummary Summarize(const TrialSetup& setup, const TrialResult& result) {
  TrialSummary s;
  s.reached = result.reached;
  s.stalled = result.stalled;
  s.tmt_s = result.tmt_s;
  if (setup.method != GuidanceMethod::kHandoff) s.attention_rate = result.attention_rate;
  s.collisions = result.collisions;
  s.geodesic_m = setup.geodesic_m;
  const double speed = setup.config.human.speed_mps;
  if (std::isfinite(s.geodesic_m) && s.geodesic_m > 0.0 && speed > 0.0) {
    s.tmt_ratio = s.tmt_s / (s.geodesic_m / speed);
  }
  std::vector<double> solve_ms;  // none for hand-off: nothing is solved
  for (const TrialStep& step : result.steps) {
    if (s.attention_rate && step.status != guidance::SolveStatus::kInvalidInput) {
      solve_ms.push_back(step.solve_ms);
    }
  }
  s.mpc_median_ms = Median(solve_ms);
  s.mpc_p95_ms = Percentile(solve_ms, 0.95);
  s.steps = int(result.steps.size());
  s.solves = result.guide.solves;
  s.fallbacks = result.guide.fallbacks;
  s.brakes = result.guide.brakes;
  s.regrown = result.guide.regrown;
  s.held_pairs = result.guide.held_pairs;
  s.relaxed = result.guide.relaxed;
  s.forward_out_of_reach = result.guide.forward_out_of_reach;
  s.solver_fallbacks = result.guide.solver_fallbacks;
  s.deadlock_breaks = result.deadlock_breaks;
  return s;
}

nlohmann::ordered_json ToJson(const TrialSummary& s) {
  using json = nlohmann::ordered_json;
  const auto optional = [](const std::optional<double>& v) { return v ? json(*v) : json(); };
  json j;
  j["reached"] = s.reached;
  j["stalled"] = s.stalled;
  j["tmt_s"] = s.tmt_s;
  j["attention_rate"] = optional(s.attention_rate);
  j["collisions"] = s.collisions;
  j["geodesic_m"] = std::isfinite(s.geodesic_m) ? json(s.geodesic_m) : json();
  j["tmt_ratio"] = optional(s.tmt_ratio);
  j["mpc_median_ms"] = s.mpc_median_ms;
  j["mpc_p95_ms"] = s.mpc_p95_ms;
  j["steps"] = s.steps;
  j["solves"] = s.solves;
  j["fallbacks"] = s.fallbacks;
  j["brakes"] = s.brakes;
  j["regrown"] = s.regrown;
  j["held_pairs"] = s.held_pairs;
  j["relaxed"] = s.relaxed;
  j["forward_out_of_reach"] = s.forward_out_of_reach;
  j["solver_fallbacks"] = s.solver_fallbacks;
  j["deadlock_breaks"] = s.deadlock_breaks;
  return j;
}

}  // namespace evacsim::engine
