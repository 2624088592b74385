// The quadrotor as the renderer draws it, in its body frame: x forward, y
// left, z up, origin at the centre of the body. Its colours are chosen for a
// detector: a saturated top plate, and front rotors unlike the back ones so
// that an image shows the heading.
#pragma once

#include "engine/world/triangle_mesh.h"

namespace evacsim::engine {

struct UavModelParams {
  float span_m = 0.5f;  // the extent along x and along y, rotor rim to rotor rim
  float rotor_diameter_m = 0.12f;
  int rotor_segments = 16;                           // sides of each rotor disc
  TriangleMesh::Color marker = {255, 100, 0};        // the top plate: saturated orange
  TriangleMesh::Color front_rotors = {0, 220, 255};  // cyan
  TriangleMesh::Color back_rotors = {255, 0, 170};   // magenta
  TriangleMesh::Color frame = {45, 45, 50};          // body, arms, motors, legs
  void Validate() const;  // throws std::invalid_argument naming the field
};

// A body (octagonal prism under the marker plate), four arms in an X, motors
// and rotor discs at the arm tips, and landing legs on two skids. The body,
// arms and legs scale with span_m / 0.5; every part is a closed primitive.
TriangleMesh UavModel(const UavModelParams& p = {});

}  // namespace evacsim::engine
