// The start poses of a sweep's trials: drawn per scene and start index from
// the scene's seed alone, so that a shard draws the same starts as the whole
// sweep. Either over the whole free space (Table I) or about the scene's own
// start (the repeats of Table II and the L-corridor).
#pragma once

#include <cstdint>

#include "engine/common/pose2.h"
#include "engine/scene/scene.h"
#include "engine/sim/trial_setup.h"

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

// How far a repeat moves the scene's own start: the person and the UAV,
// together, by up to radius_m and turned about the person by up to yaw_deg.
struct StartJitter {
  double radius_m = 0.5;
  double yaw_deg = 10.0;
};

// Repeat `index` of the scene's own start, drawn from the scene's seed and
// the index. Both poses are outside the inflated obstacles, the UAV in the
// person's sight, and the exit in reach from both. Throws SceneError if no
// such pose is found in 1000 draws.
StartPose JitterStart(const Scene& scene, const WorldModel& model, int index,
                      const StartJitter& jitter = {});

// The scene with the start poses, method and seed of one trial.
Scene TrialScene(const Scene& scene, const StartPose& start, GuidanceMethod method,
                 std::uint64_t seed);
// The seed of a trial: the hand-off noise of start `index`.
std::uint64_t TrialSeed(const Scene& scene, int index);

}  // namespace evacsim::engine
