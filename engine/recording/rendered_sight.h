// The person's own eyes in a 3D world: each look renders their first-person
// view with the UAV where it truly is, and the UAV detector finds it in the
// pixels. The person is given the detection only (DESIGN.md, "Seeing the UAV").
#pragma once

#include <memory>
#include <opencv2/core.hpp>

#include "engine/humans/uav_sight.h"
#include "engine/perception/uav_detector.h"
#include "engine/recording/trial_renderer.h"
#include "engine/sim/trial_setup.h"
#include "engine/world/world.h"

namespace evacsim::engine {

class RenderedSight : public UavSight {
 public:
  // The renderer (its fpv camera: the field of view, the eye height and the
  // perception image's size) and the world (the floor under the person, the
  // UAV's flight height) must outlive the sight.
  RenderedSight(TrialRenderer& renderer, const World& world,
                const UavDetectorParams& detector = {});

  UavPercept Look(const Pose2& self, const Pose2& uav) override;

  // The last look: its image and detection, and how long each part took.
  const cv::Mat& last_image() const { return image_; }
  const UavDetection& last_detection() const { return detection_; }
  double last_render_ms() const { return render_ms_; }
  double last_detect_ms() const { return detect_ms_; }

 private:
  TrialRenderer& renderer_;
  const World& world_;
  ImageCamera camera_;
  UavDetector detector_;
  cv::Mat image_;
  UavDetection detection_;
  double render_ms_ = 0.0;
  double detect_ms_ = 0.0;
};

// The sight of a setup's person through `renderer`: a rendered one when they
// look at images (LooksAtImages), else null. Throws std::invalid_argument
// when they need one and `renderer` is null.
std::unique_ptr<RenderedSight> SightFor(const TrialSetup& setup, TrialRenderer* renderer);

}  // namespace evacsim::engine
