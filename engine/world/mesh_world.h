// The 3D world of a building mesh: Bullet answers sight, collisions and
// walking; the flattened map answers where a person can stand. Sight runs
// from the person's eye to the UAV at its fixed flight height.
#pragma once

#include <memory>

#include "engine/world/bullet_scene.h"
#include "engine/world/mesh_flattening.h"
#include "engine/world/world.h"

namespace evacsim::engine {

struct MeshWorldParams {
  double eye_height_m = 1.6;   // above the floor under the person
  double uav_height_m = 1.8;   // above the building's floor level
  double uav_radius_m = 0.25;  // the UAV's collision sphere
  CapsuleParams capsule;       // the person's body

  void Validate() const;  // throws std::invalid_argument naming the field
};

class MeshWorld : public World {
 public:
  MeshWorld(std::shared_ptr<const BulletScene> scene, std::shared_ptr<const FlatMap> flat,
            const MeshWorldParams& params);

  bool IsFree(const Eigen::Vector2d& p) const override { return flat_->grid.FreeAt(p); }
  bool LineOfSight(const Eigen::Vector2d& person, const Eigen::Vector2d& uav) const override;
  bool UavSeesPerson(const Eigen::Vector2d& uav, const Eigen::Vector2d& person) const override {
    return LineOfSight(person, uav);
  }
  // The UAV's sphere touches the mesh or furniture.
  bool UavCollides(const Eigen::Vector2d& p) const override;
  Eigen::Vector2d Walk(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const override;
  double FloorHeight(const Eigen::Vector2d& p) const override;
  double UavHeight() const override { return uav_z_; }

  const FlatMap& flat() const { return *flat_; }

 private:
  std::shared_ptr<const BulletScene> scene_;
  std::shared_ptr<const FlatMap> flat_;
  MeshWorldParams params_;
  double uav_z_ = 0.0;  // absolute flight height
};

}  // namespace evacsim::engine
