// Which way is up in a mesh file, and turning its coordinates to z up.
// Files that declare nothing (OBJ, PLY, STL) are judged by their geometry:
// a building's floor is the largest area of surface at one level.
#pragma once

#include <array>
#include <string>

#include "engine/world/triangle_mesh.h"

namespace evacsim::engine {

enum class Axis { kX = 0, kY = 1, kZ = 2 };
const char* ToString(Axis axis);  // "x", "y", "z"
// Accepts x, y and z (either case).
bool ParseAxis(const std::string& text, Axis* axis);

struct UpEstimate {
  Axis axis = Axis::kZ;
  bool positive = true;  // up is +axis (the floor has more of the mesh above it)
  // Per axis: the largest area (m^2 in file units) of surface facing along it
  // within 25 cm of one level.
  std::array<double, 3> level_area{};
  // The geometry leaves no doubt: the strongest level has twice the area of
  // any other axis's, or the smallest extent is under half the next.
  bool decisive = false;
};

UpEstimate EstimateUp(const TriangleMesh& mesh);

// Rotates (right-handed, no mirror) so that `axis` (negated if !positive)
// becomes +z.
void RotateToZUp(Axis axis, bool positive, TriangleMesh* mesh);

}  // namespace evacsim::engine
