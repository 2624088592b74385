// evacsim run: one guided trial of a scene, written to an output folder.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/commands.h"
#include "engine/atomic_file.h"
#include "engine/handoff.h"
#include "engine/scene.h"
#include "engine/trajectory_log.h"
#include "engine/trial.h"
#include "guidance/nmpc_solver.h"

namespace evacsim::app {

namespace {

namespace fs = std::filesystem;

struct RunOptions {
  std::string scene = "scenes/open_area.yaml";
  std::string out = "out";
  std::uint64_t seed = 0;
  std::string method;
  const CLI::Option* seed_option = nullptr;
  const CLI::Option* method_option = nullptr;
};

nlohmann::ordered_json Summarize(const engine::Scene& scene, const engine::TrialResult& result) {
  std::vector<double> solve_ms;
  solve_ms.reserve(result.steps.size());
  for (const engine::TrialStep& s : result.steps) {
    if (s.status != guidance::SolveStatus::kInvalidInput) solve_ms.push_back(s.solve_ms);
  }
  nlohmann::ordered_json j;
  j["scene"] = scene.file;
  j["method"] = engine::ToString(scene.guidance.method);
  j["seed"] = scene.sim.seed;
  j["reached"] = result.reached;
  j["tmt_s"] = result.tmt_s;
  // The hand-off person follows checkpoints; no guide is watched.
  const bool handoff = scene.guidance.method == engine::GuidanceMethod::kHandoff;
  j["attention_rate"] =
      handoff ? nlohmann::ordered_json() : nlohmann::ordered_json(result.attention_rate);
  j["collisions"] = result.collisions;
  j["steps"] = result.steps.size();
  j["mpc_median_ms"] = engine::Median(solve_ms);
  j["mpc_p95_ms"] = engine::Percentile(solve_ms, 0.95);
  j["solves"] = result.guide.solves;
  j["fallbacks"] = result.guide.fallbacks;
  j["brakes"] = result.guide.brakes;
  return j;
}

void Run(const RunOptions& options) {
  engine::Scene scene = engine::LoadScene(options.scene);
  if (options.seed_option->count() > 0) scene.sim.seed = options.seed;
  if (options.method_option->count() > 0 &&
      !engine::ParseGuidanceMethod(options.method, &scene.guidance.method)) {
    throw std::runtime_error("--method must be context, no-context or hand-off");
  }
  engine::TrialSetup setup = engine::MakeTrialSetup(scene);
  const fs::path out(options.out);
  engine::EnsureWritableDirectory(out);  // before the run, not after it
  std::fprintf(stderr, "evacsim run: scene %s seed %llu (method %s, out %s)\n", scene.file.c_str(),
               static_cast<unsigned long long>(scene.sim.seed),
               engine::ToString(scene.guidance.method), out.string().c_str());

  const bool handoff = scene.guidance.method == engine::GuidanceMethod::kHandoff;
  engine::HandoffConfig handoff_config;
  handoff_config.speed_mps = scene.human.cone.speed_mps;
  handoff_config.dt_s = setup.config.dt_s;
  handoff_config.max_time_s = setup.config.max_time_s;
  handoff_config.exit_radius_m = setup.config.exit_radius_m;
  handoff_config.seed = scene.sim.seed;
  const engine::TrialResult result =
      handoff
          ? engine::RunHandoffTrial(*setup.world, setup.human_path, handoff_config)
          : engine::RunTrial(*setup.world, setup.route, setup.config, guidance::MakeIpoptSolver());
  const nlohmann::ordered_json summary = Summarize(scene, result);
  const fs::path csv = out / "trajectory.csv";
  const fs::path json = out / "summary.json";
  engine::WriteFileAtomically(csv, engine::FormatTrajectoryCsv(result.steps, setup.config.dt_s));
  engine::WriteFileAtomically(json, summary.dump(2) + "\n");

  std::printf(
      "%s in %.1f s, attention %s, %d collisions\n",
      result.reached ? "reached the exit" : "did not reach the exit", result.tmt_s,
      handoff ? "n/a (hand-off)" : (std::to_string(100.0 * result.attention_rate) + " %").c_str(),
      result.collisions);
  std::printf("mpc: median %.2f ms, p95 %.2f ms (%d solves, %d fallbacks, %d brakes)\n",
              summary["mpc_median_ms"].get<double>(), summary["mpc_p95_ms"].get<double>(),
              result.guide.solves, result.guide.fallbacks, result.guide.brakes);
  std::printf("wrote %s and %s\n", csv.string().c_str(), json.string().c_str());
  std::printf("%s\n", summary.dump().c_str());
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Run one guided trial of a scene");
  run->add_option("scene", options->scene, "Scene file (YAML)")->capture_default_str();
  run->add_option("--out", options->out, "Output folder for trajectory.csv and summary.json")
      ->capture_default_str();
  options->seed_option =
      run->add_option("--seed", options->seed, "Random seed (default: the scene's sim.seed)");
  options->method_option = run->add_option("--method", options->method,
                                           "Guidance method (default: the scene's guidance.method)")
                               ->check(CLI::IsMember({"context", "no-context", "hand-off"}));
  run->callback([options]() { Run(*options); });
}

}  // namespace evacsim::app
