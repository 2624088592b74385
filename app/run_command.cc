// evacsim run: one trial of a scene, written to an output folder.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "app/commands.h"
#include "app/frame_options.h"
#include "app/human_option.h"
#include "app/scene_options.h"
#include "app/seed_option.h"
#include "app/solver_option.h"
#include "app/trial_report.h"
#include "engine/common/atomic_file.h"
#include "engine/recording/frame_sequence.h"
#include "engine/recording/rendered_sight.h"
#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/evaluation.h"
#include "engine/sim/trial_human.h"

namespace evacsim::app {

namespace {

namespace fs = std::filesystem;

struct RunOptions {
  std::string scene = "scenes/simple.yaml";
  std::string out = "out";
  std::uint64_t seed = 0;
  std::string method;
  std::string messiness;
  std::string human;                         // cone, vision or keys; empty: the scene's
  std::string keys;                          // the key file; empty: the scene's
  std::optional<engine::SolverKind> solver;  // default: the scene's
  std::string video;
  engine::VideoOptions video_options;
  std::string frames;               // mesh worlds: PNG sequences into this folder
  std::string views = "composite";  // ... of these views
  const CLI::Option* seed_option = nullptr;
  const CLI::Option* method_option = nullptr;
};

// The frames and the video: rendered views of a mesh world (the composite
// for the video), the top-down map video of a 2D one.
// `renderer` is null unless a mesh world's frames or video were asked for.
void WriteRenderedOutputs(const RunOptions& options, const engine::Scene& scene,
                          const engine::TrialSetup& setup, const engine::TrialResult& result,
                          const std::vector<engine::FrameView>& views,
                          engine::TrialRenderer* renderer) {
  if (!renderer) {
    if (!options.video.empty()) {
      engine::WriteTrialVideo(setup, result, options.video, options.video_options);
    }
    return;
  }
  const std::vector<engine::Actors> actors =
      engine::TrialActors(result.steps, scene.human_start, setup.config.dt_s);
  const std::vector<double> times = StepTimes(result.steps, setup.config.dt_s);
  if (!options.frames.empty()) {
    engine::WriteFrameSequences(*renderer, actors, times, views, options.frames, &std::cerr);
  }
  if (!options.video.empty()) {
    const double fps = options.video_options.speed / setup.config.dt_s;
    engine::WriteCompositeVideo(*renderer, actors, times, options.video, fps, &std::cerr);
  }
}

void Run(const RunOptions& options) {
  const std::vector<engine::FrameView> views = ParseViews(options.views);  // before any output
  engine::SceneOptions scene_options;
  if (options.seed_option->count() > 0) scene_options.seed = options.seed;
  scene_options.messiness = MessinessOption(options.messiness);
  engine::WorldModel model;
  engine::Scene scene = engine::LoadScene(options.scene, &model, scene_options);
  PrintWarnings(model);
  if (options.method_option->count() > 0 &&
      !engine::ParseGuidanceMethod(options.method, &scene.guidance.method)) {
    throw std::runtime_error("--method must be context, no-context or hand-off");
  }
  if (options.solver) scene.guidance.solver = *options.solver;
  ApplyHumanOptions(options.human, options.keys, &scene);
  options.video_options.Validate();
  if (!options.frames.empty()) RequireMeshWorld(model, scene.file, "--frames");
  const engine::TrialSetup setup = engine::MakeTrialSetup(scene, model);
  const fs::path out(options.out);
  engine::EnsureWritableDirectory(out);  // before the run, not after it
  if (!options.video.empty()) {
    if (fs::is_directory(options.video)) {
      throw std::runtime_error(options.video + ": is a folder, not a video file name");
    }
    engine::EnsureWritableDirectory(fs::absolute(options.video).parent_path());
  }
  if (!options.frames.empty()) {
    engine::EnsureWritableDirectory(fs::absolute(options.frames).parent_path());
  }
  std::fprintf(stderr, "evacsim run: scene %s seed %llu (method %s, solver %s, human %s, out %s)\n",
               scene.file.c_str(), static_cast<unsigned long long>(scene.sim.seed),
               engine::ToString(scene.guidance.method), engine::ToString(scene.guidance.solver),
               engine::ToString(scene.human.model), out.string().c_str());

  // The off-screen context before the run: a missing OSMesa fails at once.
  // A person who looks at images sees through it during the run.
  std::unique_ptr<engine::TrialRenderer> renderer;
  const bool looks = engine::LooksAtImages(setup);
  if (model.mesh && (!options.frames.empty() || !options.video.empty() || looks)) {
    renderer = std::make_unique<engine::TrialRenderer>(model, scene.render);
  }
  const std::unique_ptr<engine::RenderedSight> sight = engine::SightFor(setup, renderer.get());
  const engine::TrialResult result = engine::RunSetupTrial(setup, sight.get());
  const engine::TrialSummary summary = engine::Summarize(setup, result);
  const nlohmann::ordered_json json = TrialJson(scene, model, summary);

  // The trajectory's picture is drawn before the first file is written; the
  // rendered frames and video (mesh worlds) follow.
  const std::string png = TrialPng(setup, result);
  WriteRenderedOutputs(options, scene, setup, result, views, renderer.get());
  WriteTrialFiles(out, setup, result, png, json);
  PrintTrialLines(scene, result, summary);
  std::printf("wrote trajectory.csv, trajectory.png and summary.json to %s%s%s\n",
              out.string().c_str(), options.video.empty() ? "" : ", and ", options.video.c_str());
  std::printf("%s\n", json.dump().c_str());
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Run one trial of a scene");
  run->add_option("scene", options->scene, "Scene file (YAML)")->capture_default_str();
  run->add_option("--out", options->out,
                  "Output folder for trajectory.csv, trajectory.png and summary.json")
      ->capture_default_str();
  options->seed_option =
      AddSeedOption(run, &options->seed, "Random seed (default: the scene's sim.seed)");
  options->method_option = run->add_option("--method", options->method,
                                           "Guidance method (default: the scene's guidance.method)")
                               ->check(CLI::IsMember({"context", "no-context", "hand-off"}));
  AddMessinessOption(run, &options->messiness);
  AddHumanOptions(run, &options->human, &options->keys);
  AddSolverOption(run, &options->solver,
                  "NMPC backend, ipopt or structured (default: the scene's guidance.solver)");
  run->add_option("--video", options->video,
                  "Also write a video (H.264 in MP4): the rendered composite of a mesh world, "
                  "the top-down map of a 2D one");
  run->add_option("--frames", options->frames,
                  "Mesh worlds: write numbered PNG frames per view into this folder");
  run->add_option("--views", options->views,
                  "Views for --frames: fpv, chase, side, top, composite (comma-separated)")
      ->capture_default_str();
  run->add_option("--video-speed", options->video_options.speed,
                  "Simulated seconds per second of video")
      ->capture_default_str();
  run->add_option("--video-size", options->video_options.max_pixels,
                  "Longer side of the video frame, in pixels")
      ->capture_default_str();
  run->callback([options]() { Run(*options); });
}

}  // namespace evacsim::app
