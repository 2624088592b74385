// Reading a building mesh through assimp into the world frame: metres, z up.
//
// Units: the file's own (Collada <unit meter=...>, applied by assimp) times
// units_to_meters. Up: the scene's `up` names the axis as written in the
// file and wins; else the file's declaration (Collada up_axis, glTF's Y by
// its spec, FBX's UpAxis); else the geometry decides. assimp's Collada
// importer would turn Z_UP files to Y-up itself, so it is told not to: each
// declaration is honoured once, here.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/world/triangle_mesh.h"
#include "engine/world/up_axis.h"

namespace evacsim::engine {

struct MeshLoadOptions {
  double units_to_meters = 1.0;
  std::optional<Axis> up;  // as written in the file
};

struct LoadedMesh {
  TriangleMesh mesh;  // metres, z up, node transforms applied
  int dropped_degenerate = 0;
  Axis up = Axis::kZ;                 // the file's up axis that became +z
  std::string up_source;              // "scene", "file" or "geometry", for messages
  std::vector<std::string> warnings;  // one line each, naming the file
};

// Throws MeshError ("FILE: problem") for what CheckMeshFile refuses, a file
// assimp cannot read, no triangles, and vertices that are not finite.
LoadedMesh LoadMesh(const std::filesystem::path& file, const MeshLoadOptions& options);

}  // namespace evacsim::engine
