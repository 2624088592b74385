// A sweep of trials (the paper's Tables I and II): per scene and messiness
// level, K seeded starts (drawn over the free space, or the scene's own start
// jittered), every method from each, run in J worker processes. Its rows are
// what `evacsim trials` writes to results.csv (results_csv.h) and summarises
// (sweep_summary.h); each trial's run folder goes under runs/ (run_folder.h).
#pragma once

#include <cstdint>
#include <filesystem>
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
  int trial = 0;  // its index in the whole sweep: scene, messiness, start, then method
  std::string scene;
  Messiness messiness = Messiness::kZero;  // the world's (zero in 2D worlds)
  GuidanceMethod method = GuidanceMethod::kContext;
  SolverKind solver = kDefaultSolver;  // the scene's guidance.solver
  int start = 0;
  std::uint64_t seed = 0;
  StartPose pose;
  double exit_distance_m = 0.0;  // straight line from the person's start to the exit
  TrialSummary summary;
};

// The most trials a sweep may have (scenes x levels x starts x methods),
// checked before any is set up.
inline constexpr long long kMaxSweepTrials = 1000000;

struct SweepOptions {
  std::vector<GuidanceMethod> methods = {GuidanceMethod::kContext, GuidanceMethod::kNoContext,
                                         GuidanceMethod::kHandoff};
  StartSampling sampling;
  // Each scene at these levels, in this order; empty: at the scene's own.
  std::vector<Messiness> messiness;
  // > 0: this many seeded repeats of the scene's own start, each jittered
  // (JitterStart) and each with its own furniture, instead of the `sampling`
  // starts drawn over the free space.
  int repeat = 0;
  int jobs = 1;
  int shard = 0, shards = 1;  // run the trials with trial % shards == shard
  // Set: each trial's trajectory.csv and summary.json go to runs_dir /
  // RunFolder(row), written by the worker that ran it.
  std::filesystem::path runs_dir;
  // Set: a key-file person replays keys_dir / KeyFile(row) in each trial.
  std::filesystem::path keys_dir;
  // Rows of trials run before (--resume): kept as they are, not run again.
  // Each must be this sweep's trial of its number (the same scene, level,
  // start, seed and method).
  std::vector<TrialRow> finished;
  std::string finished_source;  // the file they were read from, for messages
  int StartsPerLevel() const { return repeat > 0 ? repeat : sampling.count; }
  void Validate() const;  // throws std::invalid_argument naming the field
};

// The scene of a sweep's cell: at `level`, and for repeat `repeat` (>= 0)
// of a repeated sweep with the repeat's seed (TrialSeed), from which its
// furniture and jitter are drawn; repeat < 0 (drawn starts): the scene's own
// seed. So `evacsim run SCENE --messiness LEVEL --seed SEED` flies in the
// world of a repeated sweep's row with that level and seed.
Scene CellScene(const Scene& scene, Messiness level, int repeat);

// Called in the parent process, in the order the trials finish.
using SweepProgress = std::function<void(const TrialRow& row, int done, int total)>;

// Every trial of the shard, in trial order, the finished ones included. The
// rows do not depend on jobs. `models` are the scenes' worlds (from
// LoadScene), one per scene, used where a trial's world is the scene's own;
// every other world (another level, another repeat's furniture) is built
// here. Throws SceneError when a world cannot be built, a start placed, or a
// key file read; std::runtime_error when a finished row is not this sweep's;
// std::invalid_argument for bad options, more than kMaxSweepTrials trials, or
// two scenes of one name when run folders are written.
std::vector<TrialRow> RunSweep(const std::vector<Scene>& scenes, const SweepOptions& options,
                               const SweepProgress& progress = {},
                               std::vector<WorldModel> models = {});

}  // namespace evacsim::engine
