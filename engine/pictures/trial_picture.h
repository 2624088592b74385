// The pictures of one trial: trajectory.png (the paper's top-down figure) and
// the top-down video, both drawn over the world's grid.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>

#include "engine/pictures/map_picture.h"
#include "engine/sim/trial.h"
#include "engine/sim/trial_setup.h"

namespace evacsim::engine {

// trajectory.png: the background with the human path in black and the UAV
// path in red (a hand-off trial has no UAV path).
cv::Mat DrawTrialPicture(const TrialSetup& setup, const TrialResult& result, int max_pixels = 1600);

struct VideoOptions {
  double speed = 2.0;     // simulated seconds per video second
  int max_pixels = 1080;  // the longer side of a frame
  void Validate() const;  // throws std::invalid_argument naming the field
};

// A top-down video of the run, one frame per trial step: the paths so far,
// the person with its cone of view, the UAV, a green sight line while the
// person sees the UAV, and the time, in H.264 in MP4 (video.h: written beside
// `file` and renamed into place, so a failure leaves no partial file). Throws
// std::runtime_error naming the file when it cannot be written, e.g. when this
// OpenCV build cannot encode H.264.
void WriteTrialVideo(const TrialSetup& setup, const TrialResult& result,
                     const std::filesystem::path& file, const VideoOptions& options = {});

}  // namespace evacsim::engine
