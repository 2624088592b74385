// One mesh in GPU buffers (a vertex array of positions and colours, and an
// index buffer), for a current GL context.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "engine/world/triangle_mesh.h"

namespace evacsim::engine {

class MeshBuffer {
 public:
  MeshBuffer();
  ~MeshBuffer();
  MeshBuffer(MeshBuffer&& other) noexcept;
  MeshBuffer& operator=(MeshBuffer&&) = delete;
  MeshBuffer(const MeshBuffer&) = delete;

  // Replaces the contents with these triangles of `mesh` (all if empty).
  void Upload(const TriangleMesh& mesh, const std::vector<int>& triangles = {});
  void Draw() const;
  std::size_t triangles() const { return index_count_ / 3; }
  const Eigen::AlignedBox3f& bounds() const { return bounds_; }

 private:
  unsigned vao_ = 0, vbo_ = 0, ebo_ = 0;
  std::size_t index_count_ = 0;
  Eigen::AlignedBox3f bounds_;
};

}  // namespace evacsim::engine
