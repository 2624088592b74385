// Reading a scene's mesh world: `world.mesh` and `world.furniture`.
#pragma once

#include "engine/common/yaml_reader.h"
#include "engine/scene/scene.h"

namespace evacsim::engine {

void ReadSceneMesh(const YamlReader& r, const Field& mesh, SceneMesh* out);
void ReadFurnitureLayout(const YamlReader& r, const Field& furniture, FurnitureLayout* out);

}  // namespace evacsim::engine
