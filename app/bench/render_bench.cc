// evacsim bench render: first-person frames along a scripted walk through a
// mesh scene (the person's route, evenly), drawn with the chunks the view
// meets and, in the same run, with every triangle; and the chase view.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/bench/bench.h"
#include "engine/common/statistics.h"
#include "engine/recording/trial_renderer.h"
#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"

namespace evacsim::app {
namespace {

using Clock = std::chrono::steady_clock;

struct RenderBenchOptions {
  std::string scene = "scenes/campus.yaml";
  int frames = 200;
  int width = 320, height = 240;
};

// The person walking the route from the start to the exit, `count` poses
// evenly along it, the UAV 2 m ahead at its flight height.
std::vector<engine::Actors> ScriptedWalk(const engine::TrialSetup& setup, int count) {
  const std::vector<Eigen::Vector2d>& path = setup.human_path;
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  // The point s metres along the path, and the heading of its leg.
  const auto at = [&](double s) -> std::pair<Eigen::Vector2d, double> {
    for (std::size_t i = 1; i < path.size(); ++i) {
      const Eigen::Vector2d d = path[i] - path[i - 1];
      const double leg = d.norm();
      if (s <= leg || i + 1 == path.size()) {
        const Eigen::Vector2d p = path[i - 1] + d * std::min(1.0, s / std::max(leg, 1e-9));
        return {p, std::atan2(d.y(), d.x())};
      }
      s -= leg;
    }
    return {path.back(), 0.0};
  };
  std::vector<engine::Actors> walk;
  for (int k = 0; k < count; ++k) {
    const double s = length * k / std::max(1, count - 1);
    const auto [p, yaw] = at(s);
    const auto [q, uav_yaw] = at(std::min(length, s + 2.0));
    engine::Actors a;
    a.human_feet << p, setup.world->FloorHeight(p);
    a.human_yaw = yaw;
    a.uav << q, setup.world->UavHeight();
    a.uav_yaw = uav_yaw;
    a.walk_phase = s / 1.4 * 2 * M_PI;
    a.walking = 1.0;
    walk.push_back(a);
  }
  return walk;
}

// The frames of `view` along the walk, each timed (the first frame, which
// compiles llvmpipe's shaders, is drawn before): frames per second from the
// median frame time, and the 95th percentile frame time in ms.
struct ViewTiming {
  double fps = 0.0, p95_ms = 0.0, drawn_ratio = 0.0;
};

ViewTiming TimeView(engine::TrialRenderer& renderer, engine::View view,
                    const std::vector<engine::Actors>& walk, const RenderBenchOptions& o,
                    bool cull) {
  engine::RenderStats stats;
  renderer.RenderView(view, walk.front(), o.width, o.height, &stats, cull);
  std::vector<double> ms;
  double drawn = 0.0;
  for (const engine::Actors& a : walk) {
    const auto t0 = Clock::now();
    renderer.RenderView(view, a, o.width, o.height, &stats, cull);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    drawn += double(stats.drawn_triangles) / stats.world_triangles;
  }
  return {1000.0 / engine::Median(ms), engine::Percentile(ms, 0.95), drawn / walk.size()};
}

void RunRenderBench(const RenderBenchOptions& o) {
  engine::WorldModel model;
  const engine::Scene scene = engine::LoadScene(o.scene, &model);
  const engine::TrialSetup setup = engine::MakeTrialSetup(scene, model);
  engine::TrialRenderer renderer(model, scene.render);
  std::fprintf(stderr, "bench render: scene %s, %d frames at %dx%d (%s)\n", o.scene.c_str(),
               o.frames, o.width, o.height, renderer.gl_version().c_str());
  const std::vector<engine::Actors> walk = ScriptedWalk(setup, o.frames);
  const ViewTiming fpv = TimeView(renderer, engine::View::kFpv, walk, o, true);
  const ViewTiming full = TimeView(renderer, engine::View::kFpv, walk, o, false);
  const ViewTiming chase = TimeView(renderer, engine::View::kChase, walk, o, true);
  const nlohmann::ordered_json out = {
      {"bench", "render"},
      {"scene", o.scene},
      {"gl_version", renderer.gl_version()},
      {"width", o.width},
      {"height", o.height},
      {"frames", o.frames},
      {"triangles", model.mesh->triangles.size()},
      {"fpv_fps", fpv.fps},
      {"fpv_p95_ms", fpv.p95_ms},
      {"full_mesh_fps", full.fps},
      {"full_mesh_p95_ms", full.p95_ms},
      {"culled_ratio", 1.0 - fpv.drawn_ratio},
      {"chase_fps", chase.fps},
      {"chase_p95_ms", chase.p95_ms},
  };
  std::cout << out.dump() << std::endl;
}

}  // namespace

void AddRenderBench(CLI::App* bench) {
  static RenderBenchOptions o;
  CLI::App* render = bench->add_subcommand(
      "render", "Off-screen frames of a mesh scene: first-person with and without culling, chase");
  render->add_option("--scene", o.scene, "Scene with a mesh world")->capture_default_str();
  render->add_option("--frames", o.frames, "Frames along the walk")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  render->add_option("--width", o.width, "Frame width")
      ->capture_default_str()
      ->check(CLI::Range(16, 4096));
  render->add_option("--height", o.height, "Frame height")
      ->capture_default_str()
      ->check(CLI::Range(16, 4096));
  render->callback([] { RunRenderBench(o); });
}

}  // namespace evacsim::app
