// evacsim bench trials: the throughput of a small seeded Table I sweep.
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "app/bench/bench.h"
#include "app/solver_option.h"
#include "engine/batch/sweep.h"
#include "engine/scene/scene.h"

namespace evacsim::app {
namespace {

// A small Table I sweep: trials per minute on `jobs` workers, and the full
// sweep (3 scenes x 3 methods x 40 starts) that rate implies.
void RunTrialsBench(const std::vector<std::string>& files, int starts, int jobs,
                    double min_distance, const std::optional<engine::SolverKind>& solver) {
  std::vector<engine::Scene> scenes;
  std::vector<engine::WorldModel> models(files.size());
  std::set<std::string> solvers;
  for (size_t i = 0; i < files.size(); ++i) {
    scenes.push_back(engine::LoadScene(files[i], &models[i]));  // the worlds, built once
    if (solver) scenes.back().guidance.solver = *solver;
    solvers.insert(engine::ToString(scenes.back().guidance.solver));
  }
  engine::SweepOptions options;
  options.sampling.count = starts;
  options.sampling.min_exit_distance_m = min_distance;
  options.jobs = jobs;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<engine::TrialRow> rows =
      engine::RunSweep(scenes, options, {}, std::move(models));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double simulated = 0.0;
  int reached = 0, solver_fallbacks = 0;
  for (const engine::TrialRow& r : rows) {
    simulated += r.summary.tmt_s;
    reached += r.summary.reached ? 1 : 0;
    solver_fallbacks += r.summary.solver_fallbacks;
  }
  const double per_minute = 60.0 * double(rows.size()) / wall;
  std::printf(
      "%zu trials (%d reached) on %d jobs in %.1f s: %.1f trials per minute, %.1f "
      "simulated seconds per second\n",
      rows.size(), reached, jobs, wall, per_minute, simulated / wall);
  nlohmann::ordered_json j;
  j["trials"] = rows.size();
  j["reached"] = reached;
  // The scenes' solver; "mixed" when they name different ones.
  j["solver"] = solvers.size() == 1 ? *solvers.begin() : "mixed";
  j["solver_fallbacks"] = solver_fallbacks;
  j["jobs"] = jobs;
  j["wall_s"] = wall;
  j["trials_per_minute"] = per_minute;
  j["simulated_s_per_wall_s"] = simulated / wall;
  j["full_sweep_min"] = 3 * 3 * 40 / per_minute;
  std::printf("%s\n", j.dump().c_str());
}

}  // namespace

void AddTrialsBench(CLI::App* bench) {
  CLI::App* trials = bench->add_subcommand(
      "trials", "Throughput of evacsim trials: a small seeded sweep of every method");
  static std::vector<std::string> trial_scenes = {"scenes/simple.yaml", "scenes/maze.yaml",
                                                  "scenes/forest.yaml"};
  static int trial_starts = 4, trial_jobs = 2;
  static double trial_min_distance = engine::StartSampling{}.min_exit_distance_m;
  static std::optional<engine::SolverKind> trial_solver;
  trials->add_option("scenes", trial_scenes, "Scene files")->capture_default_str();
  trials->add_option("--starts", trial_starts, "Starts per scene")->capture_default_str();
  trials->add_option("--jobs", trial_jobs, "Worker processes")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  trials->add_option("--min-distance", trial_min_distance, "Least start distance to the exit (m)")
      ->capture_default_str();
  AddSolverOption(trials, &trial_solver,
                  "NMPC backend, ipopt or structured (default: each scene's guidance.solver)");
  trials->callback([] {
    RunTrialsBench(trial_scenes, trial_starts, trial_jobs, trial_min_distance, trial_solver);
  });
}

}  // namespace evacsim::app
