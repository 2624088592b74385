// Renders the frames of a mesh-world trial: each view, and the composite.
// Owns the off-screen context, so one lives per process at a time.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "engine/render/actors.h"
#include "engine/render/render_settings.h"
#include "engine/render/scene_renderer.h"
#include "engine/sim/trial_setup.h"

namespace evacsim::engine {

class OffscreenContext;

// What a frame shows: one of the four views, or the composite of them.
struct FrameView {
  bool composite = false;
  View view = View::kFpv;
  std::string Name() const;  // fpv, chase, side, top or composite
};
// Accepts fpv, chase, side, top and composite.
bool ParseFrameView(const std::string& text, FrameView* view);

class TrialRenderer {
 public:
  // model must be a mesh world's (its mesh and furniture). Throws
  // RenderError when no GL context can be made.
  TrialRenderer(const WorldModel& model, const RenderSettings& settings);
  ~TrialRenderer();

  // At settings.width x settings.height (a view's camera, the person's own
  // body left out of their view).
  cv::Mat Render(const FrameView& view, const Actors& actors, double time_s);
  cv::Mat RenderView(View view, const Actors& actors, int width, int height,
                     RenderStats* stats = nullptr, bool cull = true);
  // From any camera (the tests' own).
  cv::Mat RenderCamera(const Camera& camera, const Actors& actors, int width, int height);
  const std::string& gl_version() const { return gl_version_; }
  const RenderSettings& settings() const { return settings_; }

 private:
  std::unique_ptr<OffscreenContext> context_;
  std::unique_ptr<SceneRenderer> scene_;
  RenderSettings settings_;
  std::string gl_version_;
};

}  // namespace evacsim::engine
