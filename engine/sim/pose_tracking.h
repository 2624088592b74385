// An LPS-like pose source: what the planner and the log see of the person's
// and the UAV's positions when a scene has `tracking:` (DESIGN.md, "The pose
// source"). The paper's real-world run (Sec. IV-D) tracked both with
// Crazyflie's Local Positioning System: poses at 10 Hz, within +-10 cm.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "engine/common/pose2.h"

namespace evacsim::engine {

struct PoseTrackingParams {
  // Samples a second. Between samples the last one is held; a rate above the
  // control rate (1 / sim.dt) gives a fresh sample every step.
  double rate_hz = 10.0;
  // The bound of the error on each axis (m): uniform in [-noise_m, +noise_m].
  double noise_m = 0.1;

  void Validate() const;  // throws std::invalid_argument naming the field
};

// The two positions as the source gives them at one time.
struct TrackedPoses {
  Pose2 human;  // the position with the source's error; the yaw exact
  Eigen::Vector2d uav = Eigen::Vector2d::Zero();
};

class PoseTracker {
 public:
  // The draws come from the trial's seed through a stream of their own, so
  // that no other draw of the trial changes when tracking is switched on.
  PoseTracker(const PoseTrackingParams& params, std::uint64_t trial_seed);

  // The poses the source gives at time t (s from the trial's start, never
  // decreasing). The source samples at t = 0, 1/rate, 2/rate, ...; each sample
  // is taken at the first call at or after its time, of the true poses given,
  // and held until the next.
  const TrackedPoses& Observe(double t, const Pose2& human, const Eigen::Vector2d& uav);

  long samples() const { return samples_; }  // taken so far

 private:
  double Noise();  // one draw in [-noise_m, +noise_m]

  PoseTrackingParams params_;
  std::mt19937_64 rng_;
  TrackedPoses held_;
  long samples_ = 0;
  long next_ = 0;  // the index of the next sample due, at next_ / rate_hz
};

}  // namespace evacsim::engine
