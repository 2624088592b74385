#include "engine/render/view_cameras.h"

#include <cmath>

namespace evacsim::engine {
namespace {

Eigen::Vector3d Heading(double yaw) {
  return {std::cos(yaw), std::sin(yaw), 0.0};
}

}  // namespace

Camera ViewCameraFor(View view, const RenderSettings& settings, const Actors& actors) {
  const ViewCamera& v = settings.camera(view);
  Camera c;
  c.fov_x_deg = v.fov_deg;
  c.near_m = v.near_m;
  c.far_m = v.far_m;
  c.cut_z = actors.human_feet.z() + v.cut_m;
  const Eigen::Vector3d mid = 0.5 * (actors.uav + actors.human_feet);
  switch (view) {
    case View::kFpv:
      c.eye = actors.human_feet + Eigen::Vector3d(0, 0, settings.eye_height_m);
      c.target = c.eye + Heading(actors.human_yaw);
      break;
    case View::kChase:
      c.eye =
          actors.uav - v.distance_m * Heading(actors.uav_yaw) + Eigen::Vector3d(0, 0, v.height_m);
      c.target = actors.uav;
      break;
    case View::kSide: {
      const Eigen::Vector3d along = actors.uav - actors.human_feet;
      const double yaw =
          along.head<2>().norm() > 0.1 ? std::atan2(along.y(), along.x()) : actors.human_yaw;
      c.eye = mid + v.distance_m * Heading(yaw + M_PI / 2) + Eigen::Vector3d(0, 0, v.height_m);
      c.target = mid;
      break;
    }
    case View::kTop:
      c.eye = mid + Eigen::Vector3d(0, 0, v.height_m);
      c.target = mid;
      c.up = Eigen::Vector3d::UnitY();  // north up, as the map pictures
      break;
  }
  return c;
}

}  // namespace evacsim::engine
