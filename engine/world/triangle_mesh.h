// A triangle mesh in the world frame: metres, x east, y north, z up. What the
// loader hands to the flattening and to Bullet, whatever the file's format.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace evacsim::engine {

struct TriangleMesh {
  using Color = std::array<std::uint8_t, 3>;  // sRGB

  std::vector<Eigen::Vector3f> vertices;
  std::vector<Color> colors;  // per vertex, or empty
  std::vector<Eigen::Vector3i> triangles;

  Eigen::AlignedBox3f Bounds() const {
    Eigen::AlignedBox3f box;
    for (const Eigen::Vector3f& v : vertices) box.extend(v);
    return box;
  }
};

// A piece of furniture as Bullet and the flattening see it: an upright box
// standing on the floor, turned by yaw about z.
struct FurnitureBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        // metres
  Eigen::Vector3d half_extents = Eigen::Vector3d::Ones();  // along the box's own axes
  double yaw = 0.0;                                        // radians
};

}  // namespace evacsim::engine
