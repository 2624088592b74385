// evacsim bench trial3d: a whole seeded campus trial with the vision person,
// who renders their view and runs the UAV detector at each look (10 Hz).
// Realtime factor (simulated seconds per wall second) and the median share of
// each part of a step: rendering, detection, the NMPC solve, the whole step.
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/bench/bench.h"
#include "app/scene_options.h"
#include "app/seed_option.h"
#include "engine/common/statistics.h"
#include "engine/recording/rendered_sight.h"
#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/evaluation.h"

namespace evacsim::app {
namespace {

using Clock = std::chrono::steady_clock;

struct Trial3dBenchOptions {
  std::string scene = "scenes/campus.yaml";
  std::string messiness = "medium";
  std::uint64_t seed = 1;
};

// Per step: the look's render and detection (0 when no look was due), the
// solve and the whole step, each in ms.
struct StepTimes {
  std::vector<double> render, detect, solve, step;
};

void RunTrial3dBench(const Trial3dBenchOptions& o) {
  engine::SceneOptions scene_options;
  scene_options.messiness = MessinessOption(o.messiness);
  scene_options.seed = o.seed;
  engine::WorldModel model;
  engine::Scene scene = engine::LoadScene(o.scene, &model, scene_options);
  if (!model.mesh) throw std::runtime_error(o.scene + ": bench trial3d needs a mesh world");
  PrintWarnings(model);
  scene.human.model = engine::HumanModel::kVision;
  const engine::TrialSetup setup = engine::MakeTrialSetup(scene, model);
  engine::TrialRenderer renderer(model, scene.render);
  engine::RenderedSight sight(renderer, *setup.world);
  std::fprintf(stderr, "bench trial3d: scene %s, messiness %s, seed %llu, vision person at %dx%d\n",
               o.scene.c_str(), engine::ToString(scene.messiness),
               static_cast<unsigned long long>(scene.sim.seed), scene.render.perception_width,
               scene.render.perception_height);

  StepTimes times;
  auto last = Clock::now();
  const auto t0 = last;
  const engine::TrialResult result =
      engine::RunSetupTrial(setup, &sight, [&](const guidance::Guide&, const engine::TrialStep& s) {
        const auto now = Clock::now();
        times.step.push_back(std::chrono::duration<double, std::milli>(now - last).count());
        last = now;
        times.render.push_back(sight.last_render_ms());
        times.detect.push_back(sight.last_detect_ms());
        times.solve.push_back(s.solve_ms);
      });
  const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const double sim_s = result.tmt_s;

  std::printf("simulated %.1f s in %.1f s of wall time: realtime factor %.2f\n", sim_s, wall_s,
              sim_s / wall_s);
  std::printf(
      "per step (median / p95 ms): render %.2f / %.2f, detect %.3f / %.3f, solve %.2f / "
      "%.2f, step %.2f / %.2f\n",
      engine::Median(times.render), engine::Percentile(times.render, 0.95),
      engine::Median(times.detect), engine::Percentile(times.detect, 0.95),
      engine::Median(times.solve), engine::Percentile(times.solve, 0.95),
      engine::Median(times.step), engine::Percentile(times.step, 0.95));
  std::printf("%s in %.1f s, attention (detector) %.1f %%, %d collisions\n",
              result.reached ? "reached the exit" : "did not reach the exit", result.tmt_s,
              100.0 * result.attention_rate, result.collisions);
  nlohmann::ordered_json j;
  j["benchmark"] = "trial3d";
  j["scene"] = o.scene;
  j["messiness"] = engine::ToString(scene.messiness);
  j["seed"] = scene.sim.seed;
  j["steps"] = result.steps.size();
  j["reached"] = result.reached;
  j["sim_s"] = sim_s;
  j["wall_s"] = wall_s;
  j["realtime_factor"] = sim_s / wall_s;
  j["render_ms"] = engine::Median(times.render);
  j["detect_ms"] = engine::Median(times.detect);
  j["solve_ms"] = engine::Median(times.solve);
  j["step_ms"] = engine::Median(times.step);
  j["p95"] = {{"render_ms", engine::Percentile(times.render, 0.95)},
              {"detect_ms", engine::Percentile(times.detect, 0.95)},
              {"solve_ms", engine::Percentile(times.solve, 0.95)},
              {"step_ms", engine::Percentile(times.step, 0.95)}};
  j["attention_rate"] = result.attention_rate;
  std::printf("%s\n", j.dump().c_str());
}

}  // namespace

void AddTrial3dBench(CLI::App* bench) {
  auto o = std::make_shared<Trial3dBenchOptions>();
  CLI::App* cmd = bench->add_subcommand(
      "trial3d", "A whole campus trial with the vision person: realtime factor and step parts");
  cmd->add_option("scene", o->scene, "Mesh scene (YAML)")->capture_default_str();
  AddMessinessOption(cmd, &o->messiness)->capture_default_str();
  AddSeedOption(cmd, &o->seed, "Scene seed (furniture)")->capture_default_str();
  cmd->callback([o] { RunTrial3dBench(*o); });
}

}  // namespace evacsim::app
