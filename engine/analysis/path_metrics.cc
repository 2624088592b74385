#include "engine/analysis/path_metrics.h"

#include <algorithm>
#include <boost/geometry/algorithms/discrete_frechet_distance.hpp>
#include <boost/geometry/geometries/linestring.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/strategies/cartesian/distance_pythagoras.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

namespace evacsim::engine {
namespace {

namespace bg = boost::geometry;
using Point = bg::model::d2::point_xy<double>;
using Line = bg::model::linestring<Point>;

Line ToLine(const std::vector<PathPoint>& p) {
  Line line;
  line.reserve(p.size());
  for (const PathPoint& q : p) line.emplace_back(q[0], q[1]);
  return line;
}

}  // namespace

void PathMetricsParams::Validate() const {
  if (!(step_s > 0.0 && step_s <= 10.0)) {
    throw std::invalid_argument("step_s must be in (0, 10] s, got " + std::to_string(step_s));
  }
  if (!(window_s >= 0.0 && window_s <= 600.0)) {
    throw std::invalid_argument("window_s must be in [0, 600] s, got " + std::to_string(window_s));
  }
}

std::vector<PathPoint> ResampleUniform(const std::vector<double>& t,
                                       const std::vector<PathPoint>& p, double step_s) {
  std::vector<PathPoint> out;
  if (t.empty()) return out;
  const size_t n = size_t(std::floor((t.back() - t.front()) / step_s + 1e-9)) + 1;
  out.reserve(n);
  size_t j = 0;
  for (size_t i = 0; i < n; ++i) {
    const double ti = t.front() + double(i) * step_s;
    while (j + 2 < t.size() && t[j + 1] < ti) ++j;
    const size_t k = std::min(j + 1, t.size() - 1);
    const double span = t[k] - t[j];
    const double s = span > 0.0 ? std::clamp((ti - t[j]) / span, 0.0, 1.0) : 0.0;
    out.push_back({p[j][0] + s * (p[k][0] - p[j][0]), p[j][1] + s * (p[k][1] - p[j][1])});
  }
  return out;
}

std::vector<PathPoint> MovingAverage(const std::vector<PathPoint>& p, double step_s,
                                     double window_s) {
  const long half = long(std::floor(0.5 * window_s / step_s + 1e-9));
  const long n = long(p.size());
  // Prefix sums: each window's mean in O(1).
  std::vector<PathPoint> sum(p.size() + 1, PathPoint{0.0, 0.0});
  for (long i = 0; i < n; ++i) sum[i + 1] = {sum[i][0] + p[i][0], sum[i][1] + p[i][1]};
  std::vector<PathPoint> out(p.size());
  for (long i = 0; i < n; ++i) {
    const long lo = std::max(0L, i - half), hi = std::min(n - 1, i + half);
    const double count = double(hi - lo + 1);
    out[i] = {(sum[hi + 1][0] - sum[lo][0]) / count, (sum[hi + 1][1] - sum[lo][1]) / count};
  }
  return out;
}

double DiscreteFrechet(const std::vector<PathPoint>& a, const std::vector<PathPoint>& b) {
  if (a.empty() || b.empty()) throw std::invalid_argument("DiscreteFrechet: an empty path");
  return bg::discrete_frechet_distance(ToLine(a), ToLine(b));
}

double PeakSpeed(const std::vector<PathPoint>& p, double step_s) {
  double peak = 0.0;
  for (size_t i = 1; i + 1 < p.size(); ++i) {
    const double dx = p[i + 1][0] - p[i - 1][0], dy = p[i + 1][1] - p[i - 1][1];
    peak = std::max(peak, std::hypot(dx, dy) / (2.0 * step_s));
  }
  if (p.size() == 2) peak = std::hypot(p[1][0] - p[0][0], p[1][1] - p[0][1]) / step_s;
  return peak;
}

RunMetrics AnalyzeRun(const RunPaths& run, const PathMetricsParams& params) {
  params.Validate();
  const auto smooth = [&](const std::vector<PathPoint>& path) {
    return MovingAverage(ResampleUniform(run.t, path, params.step_s), params.step_s,
                         params.window_s);
  };
  const std::vector<PathPoint> human = smooth(run.human), robot = smooth(run.robot);
  return {DiscreteFrechet(human, robot), PeakSpeed(human, params.step_s)};
}

}  // namespace evacsim::engine
