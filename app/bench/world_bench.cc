// evacsim bench world: the 3D world of a mesh scene. Load, BVH build and
// flattening (median of repeats); one line-of-sight query (median of
// batches); and the world's share of one step of a real guided trial,
// measured by timing every World call the loop makes.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "app/bench/bench.h"
#include "app/scene_options.h"
#include "app/seed_option.h"
#include "engine/common/statistics.h"
#include "engine/scene/mesh_world_builder.h"
#include "engine/scene/scene.h"
#include "engine/scene/trial_builder.h"
#include "engine/sim/evaluation.h"

namespace evacsim::app {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Forwards to a world and adds up the time its calls take.
class TimedWorld : public engine::World {
  template <typename F>
  auto Time(F f) const -> decltype(f()) {
    const auto t0 = Clock::now();
    auto result = f();
    seconds_ += Seconds(t0);
    return result;
  }

 public:
  explicit TimedWorld(const engine::World& inner) : inner_(inner) {}
  bool IsFree(const Eigen::Vector2d& p) const override {
    return Time([&] { return inner_.IsFree(p); });
  }
  bool LineOfSight(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const override {
    return Time([&] { return inner_.LineOfSight(a, b); });
  }
  bool UavSeesPerson(const Eigen::Vector2d& uav, const Eigen::Vector2d& person) const override {
    return Time([&] { return inner_.UavSeesPerson(uav, person); });
  }
  bool UavCollides(const Eigen::Vector2d& p) const override {
    return Time([&] { return inner_.UavCollides(p); });
  }
  Eigen::Vector2d Walk(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const override {
    return Time([&] { return inner_.Walk(from, to); });
  }
  double FloorHeight(const Eigen::Vector2d& p) const override {
    return Time([&] { return inner_.FloorHeight(p); });
  }
  double UavHeight() const override { return inner_.UavHeight(); }

  double TakeSeconds() const {
    const double s = seconds_;
    seconds_ = 0.0;
    return s;
  }

 private:
  const engine::World& inner_;
  mutable double seconds_ = 0.0;
};

struct WorldBenchOptions {
  std::string scene = "scenes/campus.yaml";
  std::string messiness;
  int repeats = 3;
  int queries = 200000;
  std::uint64_t seed = 1;
};

// Sight lines between random free points, timed in batches of 1000.
std::vector<double> TimeSightLines(const engine::WorldModel& model, int queries, std::uint64_t seed,
                                   int* clear) {
  std::vector<Eigen::Vector2d> free;
  const guidance::OccupancyGrid& grid = *model.grid;
  for (int y = 0; y < grid.height; y += 3) {
    for (int x = 0; x < grid.width; x += 3) {
      if (grid.Free(x, y)) free.push_back(grid.CellCenter(x, y));
    }
  }
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, free.size() - 1);
  constexpr int kBatch = 1000;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> pairs(kBatch);
  std::vector<double> us;
  for (int done = 0; done < queries; done += kBatch) {
    for (auto& p : pairs) p = {free[pick(rng)], free[pick(rng)]};
    const auto t0 = Clock::now();
    for (const auto& [a, b] : pairs) *clear += model.world->LineOfSight(a, b) ? 1 : 0;
    us.push_back(Seconds(t0) * 1e6 / kBatch);
  }
  return us;
}

void RunWorldBench(const WorldBenchOptions& o) {
  engine::SceneOptions scene_options;
  scene_options.messiness = MessinessOption(o.messiness);
  std::fprintf(stderr, "bench world: scene %s, %d builds, %d sight lines, one guided trial\n",
               o.scene.c_str(), o.repeats, o.queries);
  std::vector<double> build_s;
  engine::WorldModel model;
  engine::Scene scene;
  for (int i = 0; i < o.repeats; ++i) {
    const auto t0 = Clock::now();
    scene = engine::LoadScene(o.scene, &model, scene_options);  // load, flatten, BVH, map
    build_s.push_back(Seconds(t0));
  }
  if (!model.mesh) throw std::runtime_error(o.scene + ": bench world needs a mesh world");
  PrintWarnings(model);
  // Without the offline map, which the flattening feeds but is the planner's.
  std::vector<double> load_flatten_s;
  for (int i = 0; i < o.repeats; ++i) {
    const auto t0 = Clock::now();
    const engine::MeshWorldParts parts = engine::BuildMeshWorldParts(scene);
    load_flatten_s.push_back(Seconds(t0));
  }
  int clear = 0;
  const std::vector<double> los_us = TimeSightLines(model, o.queries, o.seed, &clear);

  const engine::TrialSetup setup = engine::MakeTrialSetup(scene, model);
  const TimedWorld timed(*setup.world);
  std::vector<double> step_us;
  const engine::TrialResult result = engine::RunTrial(
      timed, setup.route, setup.config, engine::MakeSimulationSolver(setup.config.solver),
      [&](const guidance::Guide&, const engine::TrialStep&) {
        step_us.push_back(timed.TakeSeconds() * 1e6);
      });
  const nlohmann::ordered_json out = {
      {"bench", "world"},
      {"scene", o.scene},
      {"messiness", engine::ToString(scene.messiness)},
      {"triangles", model.mesh->triangles.size()},
      {"furniture", model.furniture.size()},
      {"grid_cells", model.grid->cells.size()},
      {"load_flatten_s", engine::Median(load_flatten_s)},
      {"scene_build_s", engine::Median(build_s)},
      {"los_us", engine::Median(los_us)},
      {"los_p99_us", engine::Percentile(los_us, 0.99)},
      {"los_clear_fraction", double(clear) / (los_us.size() * 1000.0)},
      {"step_us", engine::Median(step_us)},
      {"step_p95_us", engine::Percentile(step_us, 0.95)},
      {"trial_steps", result.steps.size()},
      {"trial_reached", result.reached},
  };
  std::cout << out.dump() << std::endl;
}

}  // namespace

void AddWorldBench(CLI::App* bench) {
  static WorldBenchOptions o;
  CLI::App* world = bench->add_subcommand(
      "world", "3D world of a mesh scene: load and flatten, sight lines, world time per step");
  world->add_option("--scene", o.scene, "Scene with a mesh world")->capture_default_str();
  AddMessinessOption(world, &o.messiness);
  world->add_option("--repeats", o.repeats, "Builds (median)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  world->add_option("--queries", o.queries, "Line-of-sight queries")
      ->capture_default_str()
      ->check(CLI::Range(1000, 100000000));
  AddSeedOption(world, &o.seed, "Seed of the query points")->capture_default_str();
  world->callback([] { RunWorldBench(o); });
}

}  // namespace evacsim::app
