#include "engine/sim/pose_tracking.h"

#include <cmath>

#include "engine/common/check_parameter.h"

namespace evacsim::engine {

void PoseTrackingParams::Validate() const {
  CheckParameter("tracking.rate", rate_hz, rate_hz > 0.0 && rate_hz <= 1000.0);
  CheckParameter("tracking.noise", noise_m, noise_m >= 0.0 && noise_m <= 1.0);
}

namespace {

// SplitMix64's finaliser: the tracker's stream from the trial's seed. The
// hand-off noise draws from std::mt19937_64(seed) itself; the tag keeps the
// two streams apart.
std::uint64_t TrackerSeed(std::uint64_t seed) {
  std::uint64_t z = (seed ^ 0x4c50535f706f7365ULL) + 0x9e3779b97f4a7c15ULL;  // "LPS_pose"
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

const PoseTrackingParams& Validated(const PoseTrackingParams& params) {
  params.Validate();
  return params;
}

// A sample is due when t is within this fraction of a period of its time, so
// that 0.1 s steps meet 10 Hz samples despite rounding in i * dt.
constexpr double kDueTolerance = 1e-6;

}  // namespace

PoseTracker::PoseTracker(const PoseTrackingParams& params, std::uint64_t trial_seed)
    : params_(Validated(params)), rng_(TrackerSeed(trial_seed)) {}

// Uniform over the bound: the paper gives the LPS error only as +-10 cm, a
// bound and no distribution, and the uniform is the widest spread that keeps
// every error within it (standard deviation noise / sqrt(3), 5.8 cm at 0.1 m).
// Made from the top 53 bits rather than by a std distribution, whose
// algorithm the standard leaves to the library, so the draws are the same on
// every machine.
double PoseTracker::Noise() {
  const double u = static_cast<double>(rng_() >> 11) * 0x1.0p-53;  // [0, 1)
  return (2.0 * u - 1.0) * params_.noise_m;
}

const TrackedPoses& PoseTracker::Observe(double t, const Pose2& human, const Eigen::Vector2d& uav) {
  const double periods = t * params_.rate_hz + kDueTolerance;
  if (periods < static_cast<double>(next_)) return held_;
  // Four draws a sample, always in this order, so the stream does not depend
  // on the poses.
  const double hx = Noise(), hy = Noise(), ux = Noise(), uy = Noise();
  held_.human = Pose2{human.position + Eigen::Vector2d(hx, hy), human.yaw};
  held_.uav = uav + Eigen::Vector2d(ux, uy);
  ++samples_;
  next_ = static_cast<long>(std::floor(periods)) + 1;
  return held_;
}

}  // namespace evacsim::engine
