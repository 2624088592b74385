#include "engine/world/building_extent.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace evacsim::engine {
namespace {

// Triangle centres farther apart than this along an axis, with none between,
// belong to different things: the building and a stray.
constexpr double kGapM = 20.0;
constexpr double kMarginFraction = 0.05;
constexpr double kMarginM = 1.0;

Eigen::Vector2d Centre(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  return ((mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0f)
      .head<2>()
      .cast<double>();
}

// Of the runs of sorted values with no gap over kGapM, the one with the most
// values: its first and last.
std::pair<double, double> DensestRun(std::vector<double>* values) {
  std::sort(values->begin(), values->end());
  const std::vector<double>& v = *values;
  std::size_t best_begin = 0, best_end = 0, begin = 0;
  for (std::size_t i = 1; i <= v.size(); ++i) {
    if (i < v.size() && v[i] - v[i - 1] <= kGapM) continue;
    if (i - begin > best_end - best_begin) best_begin = begin, best_end = i;
    begin = i;
  }
  return {v[best_begin], v[best_end - 1]};
}

}  // namespace

BuildingExtent FindBuildingExtent(const TriangleMesh& mesh) {
  std::vector<double> xs, ys;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector2d c = Centre(mesh, t);
    xs.push_back(c.x());
    ys.push_back(c.y());
  }
  BuildingExtent extent;
  if (xs.empty()) return extent;
  const auto [x0, x1] = DensestRun(&xs);
  const auto [y0, y1] = DensestRun(&ys);
  const Eigen::Vector2d lo(x0, y0), hi(x1, y1);
  const Eigen::Vector2d margin = (kMarginFraction * (hi - lo)).array() + kMarginM;
  const Eigen::AlignedBox2d outer(lo - margin, hi + margin);
  // Shrink to what lies inside, but never past the outer box: a ground plane
  // under the building reaches far beyond it.
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (!outer.contains(Centre(mesh, t))) {
      ++extent.left_out;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      extent.box.extend(mesh.vertices[t[k]].head<2>().cast<double>());
    }
  }
  extent.box = extent.box.intersection(outer);
  return extent;
}

}  // namespace evacsim::engine
