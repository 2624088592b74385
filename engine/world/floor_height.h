// The height of an uneven floor under each point of a scanned building, so
// that the flattening measures obstacles from the floor under them rather
// than from one global z: a scan's floor has bumps of a few centimetres,
// which a fixed band would read as obstacles or miss low ones.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

namespace evacsim::engine {

// A triangle in metres, z up, already checked finite and of non-zero area.
using Triangle3d = std::array<Eigen::Vector3d, 3>;

struct FloorHeightParams {
  double tile_m = 0.5;          // the floor is estimated per tile of this side
  double min_normal_z = 0.9;    // |n_z| above this: a horizontal surface (up or down)
  double level_window_m = 0.3;  // floor lies within this of the dominant level
  double max_gap_m = 1.0;       // tiles with no floor are filled across gaps up to this
  void Validate() const;        // throws std::invalid_argument naming the field
};

// The floor per tile, interpolated between tile centres.
class FloorHeight {
 public:
  FloorHeight() = default;

  // The floor over bounds from the triangles' near-horizontal surfaces: the
  // dominant level (the lowest strong mode of the area-weighted height
  // histogram), then per tile the lowest surface near that level, filled
  // across small gaps and cleaned of outliers. A desk top or a stair tread
  // well above the level is never floor.
  static FloorHeight Estimate(const std::vector<Triangle3d>& triangles,
                              const Eigen::AlignedBox2d& bounds, const FloorHeightParams& params);

  // The floor under p, bilinear between the known tile centres around it;
  // NaN where p's tile has no floor (outside the building, a void) or p is
  // outside the bounds.
  double At(const Eigen::Vector2d& p) const;

  double level() const { return level_; }  // the dominant floor level, NaN if no floor
  int tiles_x() const { return tiles_x_; }
  int tiles_y() const { return tiles_y_; }
  double tile_m() const { return tile_m_; }
  // Row-major from the smallest y, NaN where no floor.
  const std::vector<float>& tiles() const { return tiles_; }

 private:
  double TileAt(int x, int y) const { return tiles_[std::size_t(y) * tiles_x_ + x]; }

  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double tile_m_ = 0.5;
  int tiles_x_ = 0, tiles_y_ = 0;
  double level_ = 0.0;
  std::vector<float> tiles_;
};

}  // namespace evacsim::engine
