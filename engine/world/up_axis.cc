#include "engine/world/up_axis.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <unordered_map>
#include <vector>

namespace evacsim::engine {
namespace {

constexpr double kBinM = 0.05;    // level histogram bin
constexpr int kWindowBins = 5;    // a level: 25 cm, for uneven floors
constexpr double kFacing = 0.95;  // |n_k| above this faces along axis k

struct Facet {
  Eigen::Vector3d centroid, normal;
  double area = 0.0;
};

Facet FacetOf(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
  const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
  const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
  const Eigen::Vector3d cross = (b - a).cross(c - a);
  const double norm = cross.norm();
  Facet f;
  f.centroid = (a + b + c) / 3.0;
  f.area = 0.5 * norm;
  f.normal = norm > 0.0 ? Eigen::Vector3d(cross / norm) : Eigen::Vector3d::Zero();
  return f;
}

// The strongest level along axis k: its area and its coordinate.
std::pair<double, double> StrongestLevel(const std::unordered_map<long long, double>& bins) {
  double best = 0.0, level = 0.0;
  for (const auto& [bin, area] : bins) {
    double sum = 0.0;
    for (int d = -kWindowBins / 2; d <= kWindowBins / 2; ++d) {
      const auto it = bins.find(bin + d);
      if (it != bins.end()) sum += it->second;
    }
    if (sum > best || (sum == best && bin * kBinM < level)) {
      best = sum;
      level = bin * kBinM;
    }
  }
  return {best, level};
}

// The axis of the strongest level, when it is clearly the strongest (a
// scanned floor is far larger than any one wall). Else (a model without a
// floor, a wall as large as the floor) the axis of the smallest extent, as
// buildings are wider than tall; the extents drop the farthest 2 % of the
// area either side, for stray geometry.
int UpAxisOf(const std::array<double, 3>& level_area, const std::vector<Facet>& facets,
             bool* decisive) {
  std::array<double, 3> sorted = level_area;
  std::sort(sorted.begin(), sorted.end());
  const int strongest =
      static_cast<int>(std::max_element(level_area.begin(), level_area.end()) - level_area.begin());
  *decisive = sorted[2] > 0.0 && sorted[2] >= 2.0 * sorted[1];
  if (*decisive || facets.empty()) return strongest;
  std::array<double, 3> extents{};
  double total = 0.0;
  for (const Facet& f : facets) total += f.area;
  for (int k = 0; k < 3; ++k) {
    std::vector<std::pair<double, double>> along;  // coordinate, area
    for (const Facet& f : facets) along.emplace_back(f.centroid[k], f.area);
    std::sort(along.begin(), along.end());
    double lo = along.front().first, hi = along.back().first, acc = 0.0;
    bool lo_set = false;
    for (const auto& [x, area] : along) {
      acc += area;
      if (!lo_set && acc >= 0.02 * total) lo = x, lo_set = true;
      if (acc <= 0.98 * total) hi = x;
    }
    extents[k] = hi - lo;
  }
  const int smallest =
      static_cast<int>(std::min_element(extents.begin(), extents.end()) - extents.begin());
  std::sort(extents.begin(), extents.end());
  *decisive = extents[0] < 0.5 * extents[1];
  return smallest;
}

}  // namespace

const char* ToString(Axis axis) {
  switch (axis) {
    case Axis::kX: return "x";
    case Axis::kY: return "y";
    case Axis::kZ: return "z";
  }
  return "?";
}

bool ParseAxis(const std::string& text, Axis* axis) {
  if (text.size() != 1) return false;
  const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
  if (c < 'x' || c > 'z') return false;
  *axis = static_cast<Axis>(c - 'x');
  return true;
}

UpEstimate EstimateUp(const TriangleMesh& mesh) {
  std::vector<Facet> facets;
  facets.reserve(mesh.triangles.size());
  std::unordered_map<long long, double> bins[3];
  for (const Eigen::Vector3i& t : mesh.triangles) {
    facets.push_back(FacetOf(mesh, t));
    const Facet& f = facets.back();
    for (int k = 0; k < 3; ++k) {
      if (std::abs(f.normal[k]) > kFacing) {
        bins[k][static_cast<long long>(std::floor(f.centroid[k] / kBinM))] += f.area;
      }
    }
  }
  UpEstimate estimate;
  double levels[3];
  for (int k = 0; k < 3; ++k) std::tie(estimate.level_area[k], levels[k]) = StrongestLevel(bins[k]);
  const int k = UpAxisOf(estimate.level_area, facets, &estimate.decisive);
  estimate.axis = static_cast<Axis>(k);
  double above = 0.0, below = 0.0;
  for (const Facet& f : facets) {
    const double offset = f.centroid[k] - levels[k];
    if (offset > kWindowBins * kBinM) above += f.area;
    if (offset < -kWindowBins * kBinM) below += f.area;
  }
  estimate.positive = above >= below;
  return estimate;
}

void RotateToZUp(Axis axis, bool positive, TriangleMesh* mesh) {
  Eigen::Matrix3f r = Eigen::Matrix3f::Identity();
  if (axis == Axis::kY) r << 1, 0, 0, 0, 0, -1, 0, 1, 0;           // (x, y, z) -> (x, -z, y)
  if (axis == Axis::kX) r << 0, 1, 0, 0, 0, 1, 1, 0, 0;            // (x, y, z) -> (y, z, x)
  if (!positive) r = Eigen::Vector3f(1, -1, -1).asDiagonal() * r;  // half a turn about x
  for (Eigen::Vector3f& v : mesh->vertices) v = r * v;
}

}  // namespace evacsim::engine
