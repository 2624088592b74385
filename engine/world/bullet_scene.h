// The Bullet collision world of a 3D trial: the scene's mesh and furniture as
// static objects, and what the trial asks of them (sight lines, the UAV's
// sphere, the ground under a point, the person's walk). Bullet stays behind a
// pimpl so that only bullet_scene.cc sees its headers.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "engine/world/triangle_mesh.h"

namespace evacsim::engine {

// The person as an upright capsule standing on its lowest point (the feet).
struct CapsuleParams {
  double radius = 0.25;       // m
  double height = 1.75;       // m, total, feet to top of head
  double step_height = 0.15;  // m; bumps up to this are climbed
};

class BulletScene {
 public:
  // The mesh becomes one static BVH triangle shape (built once, quantized),
  // each box one further static box. The mesh is copied: the scene does not
  // keep a reference to it. Throws std::invalid_argument on an empty mesh, a
  // vertex not finite, a triangle index out of range, or a box without
  // positive half extents. A moved-from scene may only be destroyed or
  // assigned to.
  BulletScene(const TriangleMesh& mesh, const std::vector<FurnitureBox>& furniture);
  ~BulletScene();
  BulletScene(BulletScene&&) noexcept;
  BulletScene& operator=(BulletScene&&) noexcept;

  // Nothing on the segment a -> b (stops at the first hit found). A segment
  // that starts or ends exactly on a surface does not count that surface,
  // nor a furniture box it starts or ends inside (Bullet's ray test sees a
  // box only from outside).
  bool SegmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  // A sphere of radius r > 0 at c overlaps the mesh or furniture (the UAV's
  // test); merely touching is not overlapping.
  bool SphereCollides(const Eigen::Vector3d& c, double r) const;

  // Height of the first surface below p, at most max_drop down; nullopt if
  // none. A surface up to 1 mm above p counts, so that feet standing on the
  // floor find it.
  std::optional<double> GroundBelow(const Eigen::Vector3d& p, double max_drop) const;

  // One step of the capsule whose feet are at `feet` toward the horizontal
  // `target` (a few tens of cm at most): it slides along walls and furniture
  // instead of passing through, keeps a few millimetres from them, climbs
  // bumps up to step_height, follows the ground down, and stays where it is
  // if its feet would find no ground within 2 * step_height below. `feet`
  // should be on the ground (from GroundBelow or the previous step): feet
  // higher in the air find no ground and stay there. Returns the new feet.
  // Throws std::invalid_argument on a capsule with radius <= 0,
  // height < 2 * radius or step_height <= 0.
  Eigen::Vector3d WalkCapsule(const Eigen::Vector3d& feet, const Eigen::Vector2d& target,
                              const CapsuleParams& capsule) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace evacsim::engine
