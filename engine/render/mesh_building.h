// Closed primitives and their placement, from which the UAV and the person
// are built: each part is modelled about its own centre and then posed.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/world/triangle_mesh.h"

namespace evacsim::engine {

// Appends part to *out with its vertices moved by pose and its indices
// offset; a part without colours is appended white (out keeps one colour per
// vertex once it has any).
void AppendTransformed(const TriangleMesh& part, const Eigen::Isometry3f& pose, TriangleMesh* out);

// The primitives are closed (every edge in two triangles, in opposite
// directions), counter-clockwise seen from outside, one colour, centred on
// the origin. They throw std::invalid_argument on a non-positive size or too
// few segments.

// A box of the given half extents along x, y, z: 8 vertices, 12 triangles.
TriangleMesh Box(const Eigen::Vector3f& half_extents, const TriangleMesh::Color& color);

// A cylinder of axis z approximated by a prism of `sides` >= 3 faces, from
// z = -height / 2 to height / 2, its corners on the radius: 4 * sides triangles.
TriangleMesh Prism(float radius, float height, int sides, const TriangleMesh::Color& color);

// A UV sphere with poles on z (exactly at +-radius): `rings` >= 2 bands of
// latitude, `segments` >= 3 of longitude; 2 * segments * (rings - 1) triangles.
TriangleMesh Sphere(float radius, int rings, int segments, const TriangleMesh::Color& color);

}  // namespace evacsim::engine
