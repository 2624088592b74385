// A sweep of trials (the paper's Table I): K seeded start poses per scene,
// every method from each, run in J worker processes. Its rows are what
// `evacsim trials` writes to results.csv (results_csv.h) and summarises
// (sweep_summary.h).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/batch/start_sampling.h"
#include "engine/scene/scene.h"
#include "engine/sim/evaluation.h"
#include "engine/sim/solver_kind.h"
#include "engine/sim/trial_setup.h"

namespace evacsim::engine {

struct TrialRow {
  int trial = 0;  // its index in the whole sweep: scene, then start, then method
  std::string scene;
  GuidanceMethod method = GuidanceMethod::kContext;
  SolverKind solver = kDefaultSolver;  // the scene's guidance.solver
  int start = 0;
  std::uint64_t seed = 0;
  StartPose pose;
  double exit_distance_m = 0.0;  // straight line from the person's start to the exit
  TrialSummary summary;
};

struct SweepOptions {
  std::vector<GuidanceMethod> methods = {GuidanceMethod::kContext, GuidanceMethod::kNoContext,
                                         GuidanceMethod::kHandoff};
  StartSampling sampling;
  int jobs = 1;
  int shard = 0, shards = 1;  // run the trials with trial % shards == shard
  void Validate() const;      // throws std::invalid_argument naming the field
};

// Called in the parent process, in the order the trials finish.
using SweepProgress = std::function<void(const TrialRow& row, int done, int total)>;

// Every trial of the shard, in trial order. The rows do not depend on jobs.
// `models` are the scenes' worlds (from LoadScene), one per scene; empty:
// they are built here. Throws SceneError when a scene's world cannot be built
// or a start placed.
std::vector<TrialRow> RunSweep(const std::vector<Scene>& scenes, const SweepOptions& options,
                               const SweepProgress& progress = {},
                               std::vector<WorldModel> models = {});

}  // namespace evacsim::engine
