// evacsim render: a still of one view of a mesh scene at time T of its run.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/frame_options.h"
#include "app/scene_options.h"
#include "engine/common/atomic_file.h"
#include "engine/pictures/canvas.h"
#include "engine/recording/rendered_sight.h"
#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/evaluation.h"

namespace evacsim::app {
namespace {

namespace fs = std::filesystem;

struct RenderOptions {
  std::string scene;
  std::string view = "composite";
  double time_s = 0.0;
  std::string out;
  std::string messiness;
};

// --out with each view's name for {view}.
std::string OutFor(const std::string& out, const engine::FrameView& view) {
  const std::size_t at = out.find("{view}");
  return at == std::string::npos ? out : out.substr(0, at) + view.Name() + out.substr(at + 6);
}

void RenderStill(const RenderOptions& o) {
  const std::vector<engine::FrameView> views = ParseViews(o.view);
  if (views.size() > 1 && o.out.find("{view}") == std::string::npos) {
    throw std::runtime_error("--out needs {view} in it for several views, e.g. out/{view}.png");
  }
  engine::SceneOptions scene_options;
  scene_options.messiness = MessinessOption(o.messiness);
  engine::WorldModel model;
  const engine::Scene scene = engine::LoadScene(o.scene, &model, scene_options);
  PrintWarnings(model);
  RequireMeshWorld(model, scene.file, "render");
  for (const engine::FrameView& view : views) {
    const std::string out = OutFor(o.out, view);
    if (fs::is_directory(out)) throw std::runtime_error(out + ": is a folder, not a PNG file name");
    engine::EnsureWritableDirectory(fs::absolute(out).parent_path());
  }
  const engine::TrialSetup setup = engine::MakeTrialSetup(scene, model);
  engine::TrialRenderer renderer(model, scene.render);  // before the run: fails at once
  const std::unique_ptr<engine::RenderedSight> sight = engine::SightFor(setup, &renderer);
  const engine::TrialResult result = engine::RunSetupTrial(setup, sight.get());
  const int step = engine::StepAt(result.steps, o.time_s - setup.config.dt_s);
  if (step < 0) throw std::runtime_error(scene.file + ": the trial has no steps");
  const std::vector<engine::Actors> actors =
      engine::TrialActors(result.steps, scene.human_start, setup.config.dt_s);
  const double t = result.steps[step].t + setup.config.dt_s;
  for (const engine::FrameView& view : views) {
    const std::string out = OutFor(o.out, view);
    engine::WriteFileAtomically(out, engine::EncodePng(renderer.Render(view, actors[step], t)));
    std::printf("wrote %s: %s at t = %.1f s of %.1f s\n", out.c_str(), view.Name().c_str(), t,
                result.tmt_s);
  }
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "A still of a mesh scene at a time of its run");
  cmd->add_option("scene", o->scene, "Scene with a mesh world")->required();
  cmd->add_option("--view", o->view,
                  "fpv, chase, side, top or composite, or several, comma-separated")
      ->capture_default_str();
  cmd->add_option("--time", o->time_s, "Seconds into the run (clamped to it)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--out", o->out, "PNG file; {view} in it is replaced by each view's name")
      ->required();
  AddMessinessOption(cmd, &o->messiness);
  cmd->callback([o] { RenderStill(*o); });
}

}  // namespace evacsim::app
