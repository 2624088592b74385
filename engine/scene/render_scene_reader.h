// Reading a scene's `render` block: the image size and each view's camera.
#pragma once

#include "engine/common/yaml_reader.h"
#include "engine/render/render_settings.h"

namespace evacsim::engine {

void ReadRenderSettings(const YamlReader& r, const Field& render, RenderSettings* out);

}  // namespace evacsim::engine
