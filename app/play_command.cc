// evacsim play: a person walks the avatar with the keys in a window, in real
// time, while the UAV guides them (issue 14); the keys go to a key file that
// `evacsim run --human keys` replays headless, step for step.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "app/commands.h"
#include "app/frame_options.h"
#include "app/play_loop.h"
#include "app/play_window.h"
#include "app/scene_options.h"
#include "app/trial_report.h"
#include "engine/common/atomic_file.h"
#include "engine/humans/key_human.h"
#include "engine/recording/rendered_sight.h"
#include "engine/recording/trial_renderer.h"
#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/evaluation.h"
#include "engine/sim/trial_human.h"

namespace evacsim::app {

namespace {

namespace fs = std::filesystem;

struct PlayOptions {
  std::string scene;
  std::string keys = "play.keys";
  std::string out = "out/play";
  double hold_s = 0.3;
};

// Before the scene is read: without a display nothing is made.
void RequireDisplay() {
  if (DisplayExists()) return;
  throw std::runtime_error(
      "play: no display (DISPLAY is not set): to replay a key file headless, run "
      "`evacsim run SCENE --human keys --keys FILE`");
}

// The scene's trial with a person steered by keys whose script starts empty
// and grows as they are pressed: the setup is made with the cone person, so
// that no key file is read, then given the key person.
engine::TrialSetup LiveKeysSetup(engine::Scene* scene, const engine::WorldModel& model) {
  scene->human.model = engine::HumanModel::kCone;
  engine::TrialSetup setup = engine::MakeTrialSetup(*scene, model);
  scene->human.model = engine::HumanModel::kKeys;
  setup.person.model = engine::HumanModel::kKeys;
  setup.person.key_script = {};
  return setup;
}

engine::Scene LoadPlayScene(const PlayOptions& options, engine::WorldModel* model) {
  engine::Scene scene = engine::LoadScene(options.scene, model);
  PrintWarnings(*model);
  RequireMeshWorld(*model, scene.file, "play");
  if (scene.guidance.method == engine::GuidanceMethod::kHandoff) {
    throw std::runtime_error(scene.file +
                             ": play needs a guide (guidance.method context or no-context)");
  }
  return scene;
}

// The trial, in the window. The person sees through a rendered sight, as a
// replay of the key file in this world does, so that attention agrees too.
engine::TrialResult PlayTrial(const engine::Scene& scene, const engine::WorldModel& model,
                              const engine::TrialSetup& setup, const PlayOptions& options,
                              engine::KeyScript* played) {
  engine::TrialRenderer renderer(model, scene.render);
  engine::RenderedSight sight(renderer, *setup.world);
  const engine::TrialHuman person = engine::MakeTrialHuman(setup, &sight);
  auto& avatar = dynamic_cast<engine::KeyHuman&>(*person.human);
  PlayWindow window("evacsim play");
  PlayLoop loop(window, renderer, avatar.script(), setup.config.human_start, setup.config.dt_s,
                options.hold_s);
  engine::TrialResult result = engine::RunTrial(
      *setup.world, setup.route, setup.config, engine::MakeSimulationSolver(setup.config.solver),
      avatar, [&](const guidance::Guide&, const engine::TrialStep& s) { loop.OnStep(s); });
  std::fprintf(stderr, "evacsim play: %s\n", loop.TimingLine().c_str());
  *played = avatar.script();
  return result;
}

void Play(const PlayOptions& options) {
  RequireDisplay();
  engine::WorldModel model;
  engine::Scene scene = LoadPlayScene(options, &model);
  const engine::TrialSetup setup = LiveKeysSetup(&scene, model);
  const fs::path out(options.out);
  engine::EnsureWritableDirectory(out);  // before the run, not after it
  engine::EnsureWritableDirectory(fs::absolute(options.keys).parent_path());
  std::fprintf(stderr, "evacsim play: scene %s (method %s, solver %s), keys to %s, out %s\n",
               scene.file.c_str(), engine::ToString(scene.guidance.method),
               engine::ToString(scene.guidance.solver), options.keys.c_str(), out.string().c_str());

  engine::KeyScript played;
  const engine::TrialResult result = PlayTrial(scene, model, setup, options, &played);
  const engine::TrialSummary summary = engine::Summarize(setup, result);
  const nlohmann::ordered_json json = TrialJson(scene, model, summary);
  const std::string png = TrialPng(setup, result);
  engine::WriteFileAtomically(options.keys, engine::FormatKeyScript(played));
  WriteTrialFiles(out, setup, result, png, json);
  PrintTrialLines(scene, result, summary);
  std::printf("wrote %s, and trajectory.csv, trajectory.png and summary.json to %s\n",
              options.keys.c_str(), out.string().c_str());
  std::printf("%s\n", json.dump().c_str());
}

}  // namespace

void AddPlayCommand(CLI::App& app) {
  auto options = std::make_shared<PlayOptions>();
  CLI::App* play = app.add_subcommand(
      "play", "Walk the person with the keys in a window while the UAV guides (needs a display)");
  play->add_option("scene", options->scene, "Scene file (YAML) with a mesh world")->required();
  play->add_option("--record-keys", options->keys,
                   "Key file to write the keys pressed to (evacsim run --human keys replays it)")
      ->capture_default_str();
  play->add_option("--out", options->out,
                   "Output folder for trajectory.csv, trajectory.png and summary.json")
      ->capture_default_str();
  play->add_option("--hold", options->hold_s,
                   "Seconds a key press walks or turns the person (the window sees no releases)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  play->callback([options]() { Play(*options); });
}

}  // namespace evacsim::app
