// One frame of play's window: the person's view at the render size, the
// chase view inset in its top-right corner, and a status line.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "engine/recording/trial_renderer.h"
#include "engine/render/actors.h"

namespace evacsim::app {

cv::Mat PlayFrame(engine::TrialRenderer& renderer, const engine::Actors& actors,
                  const std::string& status);

}  // namespace evacsim::app
