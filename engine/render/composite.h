// The composite frame, laid out as the paper's figure of the 3D run: the
// chase view large, and beside it the person's view, the side view and the
// top view, each labelled, with the time.
#pragma once

#include <opencv2/core.hpp>

namespace evacsim::engine {

struct CompositeViews {
  cv::Mat chase, fpv, side, top;  // BGR, any sizes
};

// A width x height BGR image; the chase view takes the left two thirds.
cv::Mat Compose(const CompositeViews& views, int width, int height, double time_s);

}  // namespace evacsim::engine
