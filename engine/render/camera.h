// A pinhole camera in the world frame, its matrices, its frustum, and where
// it sees a point.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>

namespace evacsim::engine {

struct Camera {
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::UnitX();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double fov_x_deg = 70.0;  // horizontal field of view
  double near_m = 0.05;
  double far_m = 200.0;
  // Above this height, faces seen from behind are not drawn: the views from
  // above see into the building through its ceiling (whose faces point down).
  double cut_z = 1e30;

  Eigen::Matrix4f View() const;
  Eigen::Matrix4f Projection(double aspect) const;  // aspect = width / height
  // The pixel (x right, y down, from the image's top-left corner) where p
  // appears, with its depth in front of the camera; nullopt behind it.
  std::optional<Eigen::Vector3d> Project(const Eigen::Vector3d& p, int width, int height) const;
};

// The six planes of a view-projection matrix; a box outside any of them is
// not seen.
class Frustum {
 public:
  explicit Frustum(const Eigen::Matrix4f& view_projection);
  bool Intersects(const Eigen::AlignedBox3f& box) const;

 private:
  std::array<Eigen::Vector4f, 6> planes_;
};

}  // namespace evacsim::engine
