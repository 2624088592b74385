// Draws the 3D world (the building mesh, its furniture, the UAV and the
// person) from a camera into an OpenCV image, off-screen. Needs a current GL
// 3.3 context (OffscreenContext); it does not know which kind.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "engine/render/actors.h"
#include "engine/render/camera.h"
#include "engine/world/triangle_mesh.h"

namespace evacsim::engine {

struct RenderStats {
  std::size_t world_triangles = 0;  // in the building mesh
  std::size_t drawn_triangles = 0;  // of those, in chunks the view met
};

class SceneRenderer {
 public:
  SceneRenderer(const TriangleMesh& world, const std::vector<FurnitureBox>& furniture,
                double chunk_m = 6.0);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // A width x height BGR image, row 0 at the top. cull = false draws every
  // chunk (the benchmark's reference).
  cv::Mat Render(const Camera& camera, const Actors& actors, int width, int height,
                 bool cull = true, RenderStats* stats = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace evacsim::engine
