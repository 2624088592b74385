#include "engine/batch/start_sampling.h"

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "engine/batch/validate_option.h"
#include "engine/scene/trial_builder.h"

namespace evacsim::engine {

namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::mt19937_64 StartRng(const Scene& scene, int index) {
  return std::mt19937_64(SplitMix64(scene.sim.seed ^ SplitMix64(std::uint64_t(index) + 1)));
}

// Both poses clear of the inflated obstacles, in sight of each other, and
// routed to the exit.
bool Placeable(const Scene& scene, const WorldModel& model, const StartPose& pose) {
  if (model.world->UavCollides(pose.human.position) ||
      model.world->UavCollides(pose.uav.position) ||
      !model.world->LineOfSight(pose.human.position, pose.uav.position)) {
    return false;
  }
  Scene routed = TrialScene(scene, pose, scene.guidance.method, 0);
  routed.human.model = HumanModel::kCone;  // the route's check needs no key file or images
  try {
    MakeTrialSetup(routed, model);
  } catch (const SceneError&) {
    return false;
  }
  return true;
}

}  // namespace

void StartSampling::Validate() const {
  CheckOption("starts", count, count >= 1);
  CheckOption("start gap", gap_m, gap_m > 0.0);
  CheckOption("min exit distance", min_exit_distance_m, min_exit_distance_m >= 0.0);
}

std::uint64_t TrialSeed(const Scene& scene, int index) {
  return SplitMix64(scene.sim.seed * 0x100000001b3ULL + std::uint64_t(index)) >> 1;
}

Scene TrialScene(const Scene& scene, const StartPose& start, GuidanceMethod method,
                 std::uint64_t seed) {
  Scene s = scene;
  s.human_start = start.human;
  s.uav_start = start.uav;
  s.guidance.method = method;
  s.sim.seed = seed;
  s.lines = {};  // the poses are not from the file any more
  return s;
}

StartPose SampleStart(const Scene& scene, const WorldModel& model, const StartSampling& sampling,
                      int index) {
  sampling.Validate();
  const guidance::OccupancyGrid& grid = *model.grid;
  std::vector<int> cells;  // free for both, far enough from the exit
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const Eigen::Vector2d c = grid.CellCenter(x, y);
      if (grid.Free(x, y) && !model.world->UavCollides(c) &&
          (c - scene.goal).norm() >= sampling.min_exit_distance_m) {
        cells.push_back(y * grid.width + x);
      }
    }
  }
  const std::string where = scene.file + ": start " + std::to_string(index) + ": ";
  if (cells.empty()) {
    throw SceneError(where + "no free cell is " + std::to_string(sampling.min_exit_distance_m) +
                     " m or more from the exit");
  }
  std::mt19937_64 rng = StartRng(scene, index);
  std::uniform_int_distribution<size_t> pick(0, cells.size() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int attempt = 0; attempt < 10000; ++attempt) {
    const int cell = cells[pick(rng)];
    const Eigen::Vector2d corner =
        grid.origin + grid.resolution * Eigen::Vector2d(cell % grid.width, cell / grid.width);
    const Eigen::Vector2d human = corner + grid.resolution * Eigen::Vector2d(unit(rng), unit(rng));
    const double angle = 2.0 * M_PI * unit(rng) - M_PI;
    const Eigen::Vector2d uav =
        human + sampling.gap_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    const StartPose pose{{human, angle}, {uav, angle}};
    if ((human - scene.goal).norm() >= sampling.min_exit_distance_m &&
        Placeable(scene, model, pose)) {
      return pose;
    }
  }
  throw SceneError(where + "no start with the exit in reach found in 10000 draws");
}

StartPose JitterStart(const Scene& scene, const WorldModel& model, int index,
                      const StartJitter& jitter) {
  std::mt19937_64 rng = StartRng(scene, index);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector2d gap = scene.uav_start.position - scene.human_start.position;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const double r = jitter.radius_m * std::sqrt(unit(rng));  // uniform over the disc
    const double direction = 2.0 * M_PI * unit(rng);
    const double turn = jitter.yaw_deg * M_PI / 180.0 * (2.0 * unit(rng) - 1.0);
    const Eigen::Vector2d human =
        scene.human_start.position + r * Eigen::Vector2d(std::cos(direction), std::sin(direction));
    const Eigen::Vector2d uav = human + Eigen::Rotation2Dd(turn) * gap;
    const StartPose pose{{human, scene.human_start.yaw + turn}, {uav, scene.uav_start.yaw + turn}};
    if (Placeable(scene, model, pose)) return pose;
  }
  throw SceneError(scene.file + ": repeat " + std::to_string(index) + ": no start within " +
                   std::to_string(jitter.radius_m) +
                   " m of the scene's with the exit in reach found in 1000 draws");
}

}  // namespace evacsim::engine
