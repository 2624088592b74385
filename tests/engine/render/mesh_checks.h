// Checks of a TriangleMesh's soundness shared by the render models' tests.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <map>
#include <utility>

#include "engine/world/triangle_mesh.h"

namespace evacsim::engine::testing {

inline Eigen::Vector3f Corner(const TriangleMesh& m, int t, int k) {
  return m.vertices[m.triangles[t][k]];
}

// Not normalised: its length is twice the area.
inline Eigen::Vector3f AreaNormal(const TriangleMesh& m, int t) {
  return (Corner(m, t, 1) - Corner(m, t, 0)).cross(Corner(m, t, 2) - Corner(m, t, 0));
}

inline Eigen::Vector3f UnitNormal(const TriangleMesh& m, int t) {
  return AreaNormal(m, t).normalized();
}

inline Eigen::Vector3f Centroid(const TriangleMesh& m, int t) {
  return (Corner(m, t, 0) + Corner(m, t, 1) + Corner(m, t, 2)) / 3.0f;
}

inline int TriangleCount(const TriangleMesh& m) {
  return static_cast<int>(m.triangles.size());
}

inline bool IndicesInRange(const TriangleMesh& m) {
  const int n = static_cast<int>(m.vertices.size());
  for (const Eigen::Vector3i& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= n) return false;
  return true;
}

inline double SmallestArea(const TriangleMesh& m) {
  double smallest = 1e30;
  for (int t = 0; t < TriangleCount(m); ++t)
    smallest = std::min(smallest, 0.5 * AreaNormal(m, t).cast<double>().norm());
  return smallest;
}

// Positive when the triangles wind counter-clockwise seen from outside.
inline double SignedVolume(const TriangleMesh& m) {
  double volume = 0.0;
  for (int t = 0; t < TriangleCount(m); ++t) {
    const Eigen::Vector3d a = Corner(m, t, 0).cast<double>(), b = Corner(m, t, 1).cast<double>(),
                          c = Corner(m, t, 2).cast<double>();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

// The directed edges (by vertex index) that are not used exactly once each
// way: zero for a closed, consistently wound surface.
inline int OpenOrMisorientedEdges(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> uses;
  for (const Eigen::Vector3i& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++uses[{t[k], t[(k + 1) % 3]}];
  int bad = 0;
  for (const auto& [edge, count] : uses) {
    const auto reverse = uses.find({edge.second, edge.first});
    if (count != 1 || reverse == uses.end() || reverse->second != 1) ++bad;
  }
  return bad;
}

// A triangle's colour when its three corners share one, else nullptr.
inline const TriangleMesh::Color* FaceColor(const TriangleMesh& m, int t) {
  const Eigen::Vector3i& f = m.triangles[t];
  const TriangleMesh::Color& c = m.colors[f[0]];
  return (m.colors[f[1]] == c && m.colors[f[2]] == c) ? &c : nullptr;
}

}  // namespace evacsim::engine::testing
