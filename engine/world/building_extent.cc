#include "engine/world/building_extent.h"

#include <algorithm>
#include <vector>

namespace evacsim::engine {
namespace {

constexpr double kTail = 0.005;  // dropped from each end, per axis
constexpr double kMarginFraction = 0.05;
constexpr double kMarginM = 1.0;

Eigen::Vector2d Centre(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  return ((mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0f)
      .head<2>()
      .cast<double>();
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
  const auto quantile = [](std::vector<double>& v, double q) {
    const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1)));
    std::nth_element(v.begin(), v.begin() + i, v.end());
    return v[i];
  };
  const Eigen::Vector2d lo(quantile(xs, kTail), quantile(ys, kTail));
  const Eigen::Vector2d hi(quantile(xs, 1 - kTail), quantile(ys, 1 - kTail));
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
