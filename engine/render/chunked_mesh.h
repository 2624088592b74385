// A large static mesh (the campus) cut into square columns of the floor
// plan, each in its own buffers with its bounds, so that a view draws only
// the chunks its frustum meets: llvmpipe's cost is the geometry.
#pragma once

#include <cstddef>
#include <vector>

#include "engine/render/camera.h"
#include "engine/render/mesh_buffer.h"

namespace evacsim::engine {

class ChunkedMesh {
 public:
  ChunkedMesh(const TriangleMesh& mesh, double chunk_m);

  // Draws the chunks `frustum` meets (every chunk without one); returns the
  // triangles drawn.
  std::size_t Draw(const Frustum* frustum) const;
  std::size_t triangles() const { return triangles_; }
  std::size_t chunks() const { return chunks_.size(); }

 private:
  std::vector<MeshBuffer> chunks_;
  std::size_t triangles_ = 0;
};

}  // namespace evacsim::engine
