#include "engine/recording/trial_renderer.h"

#include "engine/render/composite.h"
#include "engine/render/offscreen_context.h"
#include "engine/render/view_cameras.h"

namespace evacsim::engine {

std::string FrameView::Name() const {
  return composite ? "composite" : ToString(view);
}

bool ParseFrameView(const std::string& text, FrameView* view) {
  if (text == "composite") {
    view->composite = true;
    return true;
  }
  view->composite = false;
  return ParseView(text, &view->view);
}

TrialRenderer::TrialRenderer(const WorldModel& model, const RenderSettings& settings)
    : context_(std::make_unique<OffscreenContext>()), settings_(settings) {
  if (!model.mesh) throw RenderError("rendering needs a mesh world (world.mesh)");
  settings_.Validate();
  gl_version_ = context_->Version();
  scene_ = std::make_unique<SceneRenderer>(*model.mesh, model.furniture);
}

// The scene renderer goes before the context it was made in.
TrialRenderer::~TrialRenderer() {
  scene_.reset();
}

cv::Mat TrialRenderer::RenderView(View view, const Actors& actors, int width, int height,
                                  RenderStats* stats, bool cull) {
  Actors shown = actors;
  if (view == View::kFpv) shown.draw_human = false;
  return scene_->Render(ViewCameraFor(view, settings_, shown), shown, width, height, cull, stats);
}

cv::Mat TrialRenderer::RenderCamera(const Camera& camera, const Actors& actors, int width,
                                    int height) {
  return scene_->Render(camera, actors, width, height);
}

cv::Mat TrialRenderer::Render(const FrameView& view, const Actors& actors, double time_s) {
  const int w = settings_.width, h = settings_.height;
  if (!view.composite) return RenderView(view.view, actors, w, h);
  CompositeViews views;
  views.chase = RenderView(View::kChase, actors, w * 2 / 3, h);
  views.fpv = RenderView(View::kFpv, actors, w - w * 2 / 3, h / 3);
  views.side = RenderView(View::kSide, actors, w - w * 2 / 3, h / 3);
  views.top = RenderView(View::kTop, actors, w - w * 2 / 3, h - 2 * (h / 3));
  return Compose(views, w, h, time_s);
}

}  // namespace evacsim::engine
