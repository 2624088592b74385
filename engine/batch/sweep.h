// A sweep of trials (the paper's Table I): K seeded start poses per scene,
// every method from each, run on J threads, with the outputs of
// `evacsim trials` and `evacsim merge`: results.csv (one row per trial),
// summary.json (per scene and method) and table.md (beside the paper's).
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/scene/scene.h"
#include "engine/sim/evaluation.h"
#include "engine/sim/solver_kind.h"

namespace evacsim::engine {

struct StartPose {
  Pose2 human;
  Pose2 uav;
};

struct StartSampling {
  int count = 40;
  // The UAV starts this far from the person, in a random direction with a
  // clear view; the person faces it and the UAV faces away.
  double gap_m = 1.5;
  // Starts are drawn uniformly over the free cells at least this far (in a
  // straight line) from the exit. The paper's starts average 45.5 m from the
  // exit of a 54 m square map, so they cannot be uniform over the map; 38 m
  // gives means of 45.1-45.7 m on our simple, maze and forest.
  double min_exit_distance_m = 38.0;
  void Validate() const;  // throws std::invalid_argument naming the field
};

// Start `index` of a scene: drawn from its own generator, seeded by the
// scene's seed and the index, so that any subset of starts (a shard) is the
// same as in the whole sweep. Both poses are outside the inflated obstacles
// and the exit can be reached from both. Throws SceneError if no such pose is
// found in 10 000 draws.
StartPose SampleStart(const Scene& scene, const WorldModel& model, const StartSampling& sampling,
                      int index);

// The scene with the start poses, method and seed of one trial.
Scene TrialScene(const Scene& scene, const StartPose& start, GuidanceMethod method,
                 std::uint64_t seed);
// The seed of a trial: the hand-off noise of start `index`.
std::uint64_t TrialSeed(const Scene& scene, int index);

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

// Called from the worker threads (serialised) as each trial finishes.
using SweepProgress = std::function<void(const TrialRow& row, int done, int total)>;

// Every trial of the shard, in trial order. The rows do not depend on jobs.
// `models` are the scenes' worlds (from LoadScene), one per scene; empty:
// they are built here. Throws SceneError when a scene's world cannot be built
// or a start placed.
std::vector<TrialRow> RunSweep(const std::vector<Scene>& scenes, const SweepOptions& options,
                               const SweepProgress& progress = {},
                               std::vector<WorldModel> models = {});

// results.csv, with a header row; numbers in their shortest exact form, so
// that ParseResultsCsv(ResultsCsv(rows)) == rows.
std::string ResultsCsv(const std::vector<TrialRow>& rows);
// Throws std::runtime_error naming `file` and the line on malformed input.
std::vector<TrialRow> ParseResultsCsv(const std::string& text, const std::string& file);

// Per scene and method: the solver, trials, success rate, attention (mean,
// median), TMT and tmt_ratio (mean, median, of the trials that reached the
// exit), collisions, fallbacks, solver fallbacks, and the mean start distance
// to the exit.
nlohmann::ordered_json SweepSummary(const std::vector<TrialRow>& rows);
// Table I's layout, ours beside the paper's (for the scenes simple, maze and
// forest).
std::string SweepTable(const std::vector<TrialRow>& rows);

}  // namespace evacsim::engine
