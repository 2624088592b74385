// The part of a mesh that is the building. Real meshes carry strays (a few
// vertices hundreds of metres off, a lone ground plane); the flattened map
// covers the building, not their bounding box.
#pragma once

#include <Eigen/Geometry>

#include "engine/world/triangle_mesh.h"

namespace evacsim::engine {

struct BuildingExtent {
  Eigen::AlignedBox2d box;  // x, y in metres
  int left_out = 0;         // triangles whose centre lies outside it
};

// Along x and along y, the run of triangle centres with the most of them and
// no gap over 20 m: the box of those runs, grown by a margin, then shrunk to
// the triangles inside it.
BuildingExtent FindBuildingExtent(const TriangleMesh& mesh);

}  // namespace evacsim::engine
