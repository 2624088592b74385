// The paper's per-run figures of Sec. IV-D (Fig. 9): how far the robot's path
// strays from the human's (the discrete Fréchet distance) and the human's
// peak speed, both after a moving average over the tracking noise.
#pragma once

#include <vector>

#include "engine/analysis/run_paths.h"

namespace evacsim::engine {

struct PathMetricsParams {
  double step_s = 0.1;    // both paths resampled at the same times, this far apart
  double window_s = 5.0;  // the centred moving average (the paper's 5 s)
  void Validate() const;  // throws std::invalid_argument naming the field
};

struct RunMetrics {
  double frechet_m = 0.0;
  double max_speed_mps = 0.0;
};

// `p` at t.front(), t.front() + step_s, ... up to t.back(), linear between
// samples (t strictly increasing, as ReadRunPaths gives).
std::vector<PathPoint> ResampleUniform(const std::vector<double>& t,
                                       const std::vector<PathPoint>& p, double step_s);
// The mean of the samples within half a window either side; near the ends,
// of those there are.
std::vector<PathPoint> MovingAverage(const std::vector<PathPoint>& p, double step_s,
                                     double window_s);
double DiscreteFrechet(const std::vector<PathPoint>& a, const std::vector<PathPoint>& b);
// The largest central-difference speed of `p` sampled every step_s.
double PeakSpeed(const std::vector<PathPoint>& p, double step_s);

RunMetrics AnalyzeRun(const RunPaths& run, const PathMetricsParams& params = {});

}  // namespace evacsim::engine
