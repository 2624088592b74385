// Meshes built in code for the flattening's tests: noisy, subdivided
// surfaces like a photogrammetry scan's (an irregular triangle soup with
// centimetre noise), and CAD-like ones of a few huge triangles.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "engine/world/floor_height.h"
#include "engine/world/triangle_mesh.h"

namespace evacsim::engine::testing {

class ScanBuilder {
 public:
  // noise_m: the standard deviation of each vertex's displacement, clamped
  // to twice that; 0 gives exact CAD-like geometry.
  ScanBuilder(unsigned seed, double noise_m) : rng_(seed), noise_m_(noise_m) {}

  // The surface at(u, v), (u, v) in [0, 1]^2, on an nu x nv grid of quads,
  // each split along a random diagonal; a quad whose centre keep() refuses
  // is a hole.
  void AddSurface(const std::function<Eigen::Vector3d(double, double)>& at, int nu, int nv,
                  const std::function<bool(const Eigen::Vector3d&)>& keep = {}) {
    const int base = int(mesh_.vertices.size());
    for (int j = 0; j <= nv; ++j) {
      for (int i = 0; i <= nu; ++i)
        mesh_.vertices.push_back(Noisy(at(double(i) / nu, double(j) / nv)));
    }
    const auto id = [&](int i, int j) { return base + j * (nu + 1) + i; };
    std::bernoulli_distribution flip(0.5);
    for (int j = 0; j < nv; ++j) {
      for (int i = 0; i < nu; ++i) {
        if (keep && !keep(at((i + 0.5) / nu, (j + 0.5) / nv))) continue;
        const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
        if (flip(rng_)) {
          mesh_.triangles.push_back({a, b, c});
          mesh_.triangles.push_back({a, c, d});
        } else {
          mesh_.triangles.push_back({a, b, d});
          mesh_.triangles.push_back({b, c, d});
        }
      }
    }
  }

  // The floor z = height(x, y) over [x0, x1] x [y0, y1], quads of about step_m.
  void AddFloor(double x0, double y0, double x1, double y1, double step_m,
                const std::function<double(double, double)>& height,
                const std::function<bool(const Eigen::Vector3d&)>& keep = {}) {
    AddSurface(
        [=](double u, double v) {
          const double x = x0 + u * (x1 - x0), y = y0 + v * (y1 - y0);
          return Eigen::Vector3d(x, y, height(x, y));
        },
        Cells(x1 - x0, step_m), Cells(y1 - y0, step_m), keep);
  }

  // An upright box's faces, turned by yaw about z, in quads of about step_m;
  // its underside only if `underside` (a scan sees a desk's, never a wall's
  // or a block's standing on the floor). keep_local(p) sees p in the box's
  // own frame (centred), so that a hole stays where it is on the wall.
  void AddBox(const Eigen::Vector3d& center, const Eigen::Vector3d& half, double yaw, double step_m,
              const std::function<bool(const Eigen::Vector3d&)>& keep_local = {},
              bool underside = false) {
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
    for (int axis = 0; axis < 3; ++axis) {
      const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
      for (const double side : {-1.0, 1.0}) {
        if (axis == 2 && side < 0 && !underside) continue;
        const auto local = [=](double u, double v) {
          Eigen::Vector3d p;
          p[axis] = side * half[axis];
          p[ua] = (2 * u - 1) * half[ua];
          p[va] = (2 * v - 1) * half[va];
          return p;
        };
        AddSurface([=](double u, double v) { return Eigen::Vector3d(center + turn * local(u, v)); },
                   Cells(2 * half[ua], step_m), Cells(2 * half[va], step_m),
                   keep_local
                       ? std::function<bool(const Eigen::Vector3d&)>([=](const Eigen::Vector3d& p) {
                           return keep_local(turn.transpose() * (p - center));
                         })
                       : std::function<bool(const Eigen::Vector3d&)>());
      }
    }
  }

  // A wall standing on the floor from (x0, y0) to (x1, y1), thickness_m
  // thick and height_m high from z0, reaching half its thickness past both ends.
  void AddWall(double x0, double y0, double x1, double y1, double thickness_m, double z0,
               double height_m, double step_m,
               const std::function<bool(const Eigen::Vector3d&)>& keep_local = {}) {
    const Eigen::Vector2d a(x0, y0), b(x1, y1);
    const Eigen::Vector2d mid = 0.5 * (a + b);
    const double yaw = std::atan2(y1 - y0, x1 - x0);
    AddBox({mid.x(), mid.y(), z0 + 0.5 * height_m},
           {0.5 * ((b - a).norm() + thickness_m), 0.5 * thickness_m, 0.5 * height_m}, yaw, step_m,
           keep_local);
  }

  void AddTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const int base = int(mesh_.vertices.size());
    for (const Eigen::Vector3d& v : {a, b, c}) mesh_.vertices.push_back(v.cast<float>());
    mesh_.triangles.push_back({base, base + 1, base + 2});
  }
  // The quad a, b, c, d as two triangles.
  void AddQuad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
               const Eigen::Vector3d& d) {
    AddTriangle(a, b, c);
    AddTriangle(a, c, d);
  }

  const TriangleMesh& mesh() const { return mesh_; }

 private:
  static int Cells(double length_m, double step_m) {
    return std::max(1, int(std::ceil(length_m / step_m - 1e-9)));
  }
  Eigen::Vector3f Noisy(const Eigen::Vector3d& p) {
    if (noise_m_ == 0.0) return p.cast<float>();
    std::normal_distribution<double> n(0.0, noise_m_);
    Eigen::Vector3d d;
    for (int i = 0; i < 3; ++i) d[i] = std::clamp(n(rng_), -2 * noise_m_, 2 * noise_m_);
    return (p + d).cast<float>();
  }

  std::mt19937 rng_;
  double noise_m_;
  TriangleMesh mesh_;
};

inline std::vector<Triangle3d> Triangles(const TriangleMesh& mesh) {
  std::vector<Triangle3d> out;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    out.push_back({mesh.vertices[t[0]].cast<double>(), mesh.vertices[t[1]].cast<double>(),
                   mesh.vertices[t[2]].cast<double>()});
  }
  return out;
}

// Smooth bumps of 4 cm, a few metres apart: a scanned floor's unevenness.
inline double Bumps(double x, double y) {
  return 0.04 * std::sin(2 * M_PI * x / 6.0) * std::cos(2 * M_PI * y / 5.0);
}

}  // namespace evacsim::engine::testing
