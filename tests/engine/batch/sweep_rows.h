// What the sweep tests share: a tiny scene, and rows compared field by
// field, bit for bit.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "engine/batch/sweep.h"
#include "engine/scene/scene.h"

namespace evacsim::engine {

// A 12 x 6 m ellipse with the exit 3 m east of its centre: the far (west)
// end is 9 m from the exit, so starts at least 5 m away exist, and a trial
// takes a few simulated seconds.
inline const char kTinyYaml[] =
    "world: {ellipses: [{center: [0, 0], axes: [6, 3]}]}\n"
    "goal: [3, 0]\n"
    "start: {human: [-2, 0, 0], uav: [-0.5, 0, 0]}\n"
    "sim: {max_time: 30, seed: 3}\n";

inline Scene Tiny(std::uint64_t seed = 3) {
  Scene s = ParseScene(kTinyYaml, "tiny.yaml");
  s.sim.seed = seed;
  return s;
}

inline void ExpectSamePose(const Pose2& a, const Pose2& b) {
  EXPECT_EQ(a.position.x(), b.position.x());
  EXPECT_EQ(a.position.y(), b.position.y());
  EXPECT_EQ(a.yaw, b.yaw);
}

// Every field equal, bit for bit; the two measured solve times only when
// `timing`.
inline void ExpectSameRow(const TrialRow& a, const TrialRow& b, bool timing) {
  SCOPED_TRACE("trial " + std::to_string(a.trial));
  EXPECT_EQ(a.trial, b.trial);
  EXPECT_EQ(a.scene, b.scene);
  EXPECT_EQ(a.messiness, b.messiness);
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.solver, b.solver);
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.seed, b.seed);
  ExpectSamePose(a.pose.human, b.pose.human);
  ExpectSamePose(a.pose.uav, b.pose.uav);
  EXPECT_EQ(a.exit_distance_m, b.exit_distance_m);
  const TrialSummary &s = a.summary, &t = b.summary;
  EXPECT_EQ(s.reached, t.reached);
  EXPECT_EQ(s.tmt_s, t.tmt_s);
  EXPECT_EQ(s.attention_rate, t.attention_rate);
  EXPECT_EQ(s.collisions, t.collisions);
  EXPECT_EQ(s.geodesic_m, t.geodesic_m);
  EXPECT_EQ(s.tmt_ratio, t.tmt_ratio);
  if (timing) {
    EXPECT_EQ(s.mpc_median_ms, t.mpc_median_ms);
    EXPECT_EQ(s.mpc_p95_ms, t.mpc_p95_ms);
  }
  EXPECT_EQ(s.steps, t.steps);
  EXPECT_EQ(s.solves, t.solves);
  EXPECT_EQ(s.fallbacks, t.fallbacks);
  EXPECT_EQ(s.brakes, t.brakes);
  EXPECT_EQ(s.regrown, t.regrown);
  EXPECT_EQ(s.held_pairs, t.held_pairs);
  EXPECT_EQ(s.relaxed, t.relaxed);
  EXPECT_EQ(s.forward_out_of_reach, t.forward_out_of_reach);
  EXPECT_EQ(s.stalled, t.stalled);
  EXPECT_EQ(s.solver_fallbacks, t.solver_fallbacks);
  EXPECT_EQ(s.deadlock_breaks, t.deadlock_breaks);
}

inline void ExpectSameRows(const std::vector<TrialRow>& a, const std::vector<TrialRow>& b,
                           bool timing) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) ExpectSameRow(a[i], b[i], timing);
}

}  // namespace evacsim::engine
