#include "engine/render/camera.h"

#include <cmath>
#include <stdexcept>

namespace evacsim::engine {

Eigen::Matrix4f Camera::View() const {
  const Eigen::Vector3d f = (target - eye).normalized();
  if (!((target - eye).norm() > 1e-9) || !(f.cross(up).norm() > 1e-9)) {
    throw std::invalid_argument("camera: the eye is on its target or looks along its up vector");
  }
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m.cast<float>();
}

Eigen::Matrix4f Camera::Projection(double aspect) const {
  const double tx = std::tan(0.5 * fov_x_deg * M_PI / 180.0);
  const double ty = tx / aspect;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 1.0 / tx;
  p(1, 1) = 1.0 / ty;
  p(2, 2) = -(far_m + near_m) / (far_m - near_m);
  p(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  p(3, 2) = -1.0;
  return p.cast<float>();
}

std::optional<Eigen::Vector3d> Camera::Project(const Eigen::Vector3d& p, int width,
                                               int height) const {
  const Eigen::Vector4d clip = (Projection(double(width) / height) * View()).cast<double>() *
                               Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  if (clip.w() <= 1e-9) return std::nullopt;
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  return Eigen::Vector3d((ndc.x() + 1.0) * 0.5 * width, (1.0 - ndc.y()) * 0.5 * height, clip.w());
}

Frustum::Frustum(const Eigen::Matrix4f& m) {
  // Gribb and Hartmann: each plane is a sum or difference of matrix rows.
  for (int i = 0; i < 3; ++i) {
    planes_[2 * i] = (m.row(3) + m.row(i)).transpose();
    planes_[2 * i + 1] = (m.row(3) - m.row(i)).transpose();
  }
}

bool Frustum::Intersects(const Eigen::AlignedBox3f& box) const {
  for (const Eigen::Vector4f& plane : planes_) {
    // The box's corner farthest along the plane's normal.
    const Eigen::Vector3f n = plane.head<3>();
    const Eigen::Vector3f corner((n.x() >= 0 ? box.max() : box.min()).x(),
                                 (n.y() >= 0 ? box.max() : box.min()).y(),
                                 (n.z() >= 0 ? box.max() : box.min()).z());
    if (n.dot(corner) + plane.w() < 0.0f) return false;
  }
  return true;
}

}  // namespace evacsim::engine
