// The person as the renderer draws them: an articulated figure whose legs
// and arms swing with the walk, so that a detector and a viewer see a walking
// person rather than a moving capsule.
#pragma once

#include "engine/world/triangle_mesh.h"

namespace evacsim::engine {

struct AvatarPose {
  float walk_phase = 0.0f;  // radians; the left leg is furthest forward at pi / 2
  float walking = 0.0f;     // swing amplitude, 0 (standing) to 1 (a full stride)
  void Validate() const;    // throws std::invalid_argument naming the field
};

struct AvatarParams {
  float height_m = 1.75f;  // standing, feet to the top of the head
  TriangleMesh::Color skin = {224, 172, 138};
  TriangleMesh::Color shirt = {40, 80, 200};
  TriangleMesh::Color trousers = {60, 60, 66};
  TriangleMesh::Color shoes = {15, 15, 15};
  void Validate() const;  // throws std::invalid_argument naming the field
};

// The figure facing +x, y to its left, z up; the origin on the ground under
// the hips, between the ankles. Each part is a closed primitive rotated about
// its joint: the hips swing +-25 degrees with walking * sin(walk_phase) (the
// right leg in antiphase), the shoulders +-20 degrees opposite to the leg on
// their side, the knee of the leg swinging forward bends. Standing, the
// soles are at z = 0 and the head's top at height_m; walking, the figure is
// lowered until its lowest point (a heel or toe) touches z = 0.
TriangleMesh AvatarModel(const AvatarPose& pose, const AvatarParams& p = {});

}  // namespace evacsim::engine
