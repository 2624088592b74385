#include "engine/recording/rendered_sight.h"

#include <chrono>
#include <stdexcept>

#include "engine/sim/trial_human.h"

namespace evacsim::engine {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

RenderedSight::RenderedSight(TrialRenderer& renderer, const World& world,
                             const UavDetectorParams& detector)
    : renderer_(renderer), world_(world), detector_(detector) {
  camera_.width = renderer.settings().perception_width;
  camera_.height = renderer.settings().perception_height;
  camera_.fov_x_deg = renderer.settings().fpv.fov_deg;
}

UavPercept RenderedSight::Look(const Pose2& self, const Pose2& uav) {
  Actors actors;
  actors.uav = Eigen::Vector3d(uav.position.x(), uav.position.y(), world_.UavHeight());
  actors.uav_yaw = uav.yaw;
  actors.human_feet =
      Eigen::Vector3d(self.position.x(), self.position.y(), world_.FloorHeight(self.position));
  actors.human_yaw = self.yaw;
  auto t0 = std::chrono::steady_clock::now();
  image_ = renderer_.RenderView(View::kFpv, actors, camera_.width, camera_.height);
  render_ms_ = MsSince(t0);
  t0 = std::chrono::steady_clock::now();
  detection_ = detector_.Detect(image_, camera_);
  detect_ms_ = MsSince(t0);
  UavPercept p;
  p.seen = detection_.seen;
  p.bearing_rad = detection_.bearing_rad;
  p.range_m = detection_.range_m;
  return p;
}

std::unique_ptr<RenderedSight> SightFor(const TrialSetup& setup, TrialRenderer* renderer) {
  if (!LooksAtImages(setup)) return nullptr;
  if (!renderer) throw std::invalid_argument("the person looks at images: a renderer is needed");
  return std::make_unique<RenderedSight>(*renderer, *setup.world);
}

}  // namespace evacsim::engine
