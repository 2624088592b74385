#include "engine/render/chunked_mesh.h"

#include <cmath>
#include <map>
#include <utility>

namespace evacsim::engine {

ChunkedMesh::ChunkedMesh(const TriangleMesh& mesh, double chunk_m) {
  // Each triangle goes to the chunk of its centre.
  std::map<std::pair<int, int>, std::vector<int>> cells;
  for (int t = 0; t < int(mesh.triangles.size()); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3f c =
        (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0f;
    cells[{int(std::floor(c.x() / chunk_m)), int(std::floor(c.y() / chunk_m))}].push_back(t);
  }
  chunks_.reserve(cells.size());
  for (const auto& [cell, triangles] : cells) {
    chunks_.emplace_back();
    chunks_.back().Upload(mesh, triangles);
    triangles_ += triangles.size();
  }
}

std::size_t ChunkedMesh::Draw(const Frustum* frustum) const {
  std::size_t drawn = 0;
  for (const MeshBuffer& chunk : chunks_) {
    if (frustum && !frustum->Intersects(chunk.bounds())) continue;
    chunk.Draw();
    drawn += chunk.triangles();
  }
  return drawn;
}

}  // namespace evacsim::engine
