// Building a scene's mesh world: load the mesh, flatten it, place the
// furniture of the scene's messiness, and put both into Bullet; then the
// offline map over the flattened grid.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/scene/scene.h"
#include "engine/sim/trial_setup.h"
#include "engine/world/bullet_scene.h"
#include "engine/world/mesh_flattening.h"

namespace evacsim::engine {

// The 3D world without the planner's offline map.
struct MeshWorldParts {
  std::shared_ptr<const TriangleMesh> mesh;  // z up, metres
  std::shared_ptr<const FlatMap> flat;       // with the furniture
  std::shared_ptr<const BulletScene> bullet;
  std::vector<FurnitureBox> furniture;
  std::vector<int> blocked_pathways;
  std::vector<std::string> warnings;
};

// Both throw SceneError "SCENE:LINE: world.mesh: FILE: problem" for a bad mesh.
MeshWorldParts BuildMeshWorldParts(const Scene& scene);
WorldModel BuildMeshWorldModel(const Scene& scene);

}  // namespace evacsim::engine
