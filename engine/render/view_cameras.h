// Where each view's camera stands for the actors of a frame: the person's
// eye, behind the UAV, beside the pair, above the pair.
#pragma once

#include "engine/render/actors.h"
#include "engine/render/camera.h"
#include "engine/render/render_settings.h"

namespace evacsim::engine {

Camera ViewCameraFor(View view, const RenderSettings& settings, const Actors& actors);

}  // namespace evacsim::engine
