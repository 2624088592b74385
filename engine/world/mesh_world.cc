#include "engine/world/mesh_world.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/common/check_parameter.h"

namespace evacsim::engine {
namespace {

// The building's floor level: the median of the floor estimate, so that a
// mesh whose floor is not at z = 0 flies the UAV at its height above it.
double FloorLevel(const FlatMap& flat) {
  std::vector<float> z;
  for (float v : flat.floor_z) {
    if (std::isfinite(v)) z.push_back(v);
  }
  if (z.empty()) return 0.0;
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  return z[z.size() / 2];
}

}  // namespace

void MeshWorldParams::Validate() const {
  CheckParameter("human.eye_height", eye_height_m, eye_height_m > 0.0 && eye_height_m < 3.0);
  CheckParameter("uav.height", uav_height_m, uav_height_m > 0.0 && uav_height_m < 100.0);
  CheckParameter("uav.radius", uav_radius_m, uav_radius_m > 0.0 && uav_radius_m < 5.0);
}

MeshWorld::MeshWorld(std::shared_ptr<const BulletScene> scene, std::shared_ptr<const FlatMap> flat,
                     const MeshWorldParams& params)
    : scene_(std::move(scene)), flat_(std::move(flat)), params_(params) {
  params_.Validate();
  uav_z_ = FloorLevel(*flat_) + params_.uav_height_m;
}

bool MeshWorld::LineOfSight(const Eigen::Vector2d& person, const Eigen::Vector2d& uav) const {
  // The flattened floor is within a centimetre or two of the mesh's: enough
  // for an eye, and a ray cheaper.
  const Eigen::Vector3d eye(person.x(), person.y(), flat_->FloorAt(person) + params_.eye_height_m);
  return scene_->SegmentClear(eye, Eigen::Vector3d(uav.x(), uav.y(), uav_z_));
}

bool MeshWorld::UavCollides(const Eigen::Vector2d& p) const {
  return scene_->SphereCollides(Eigen::Vector3d(p.x(), p.y(), uav_z_), params_.uav_radius_m);
}

Eigen::Vector2d MeshWorld::Walk(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
  const Eigen::Vector3d feet(from.x(), from.y(), FloorHeight(from));
  return scene_->WalkCapsule(feet, to, params_.capsule).head<2>();
}

double MeshWorld::FloorHeight(const Eigen::Vector2d& p) const {
  // The mesh's own surface under the estimate: the capsule stands on it.
  const double estimate = flat_->FloorAt(p);
  const Eigen::Vector3d above(p.x(), p.y(), estimate + params_.capsule.step_height);
  return scene_->GroundBelow(above, 2.0 * params_.capsule.step_height).value_or(estimate);
}

}  // namespace evacsim::engine
