// A scanned or CAD 3D building flattened into the planner's 2D occupancy
// grid: what stands in the band a person's body fills above the local floor
// is an obstacle, the rest of the floor is free, and where there is no floor
// (outside, a void) is unknown.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "engine/world/floor_height.h"
#include "engine/world/triangle_mesh.h"
#include "guidance/mapping/occupancy_grid.h"

namespace evacsim::engine {

// What a cell with no floor under it is. A scan's missing floor is outside
// or a void; a CAD model (as Gazebo's, whose ground is the world's) often has
// no floor at all, and its rooms are still walkable.
enum class MissingFloor {
  kAuto,  // free at the floor level if under half the area has a floor, else unknown
  kUnknown,
  kFree,
};

struct FlattenParams {
  double cell_m = 0.1;  // the grid's resolution
  // Obstacles: geometry between these heights above the local floor. Below
  // is the floor and its noise, above is a ceiling, a lintel, a lamp.
  double band_low_m = 0.1;
  double band_high_m = 2.05;
  Eigen::AlignedBox2d bounds;  // the area to map; empty: the mesh's xy bounds
  // A gap between obstacles narrower than this (a hole in a wall, a slot)
  // is closed; wider doorways stay open. 0: no closing.
  double min_passage_m = 0.5;
  // A hole in the floor narrower than this (a scan gap) is floor. 0: none.
  double floor_hole_m = 0.5;
  MissingFloor missing_floor = MissingFloor::kAuto;
  FloorHeightParams floor;
  void Validate() const;  // throws std::invalid_argument naming the field
};

struct FlatMap {
  // kFree where a person can stand, kOccupied where something is in the
  // band, kUnknown where there is no floor.
  guidance::OccupancyGrid grid;
  // The floor height per cell, laid out as grid.cells; NaN where kUnknown
  // and under an obstacle with no floor estimate around it.
  std::vector<float> floor_z;
  int dropped_degenerate = 0;  // zero-area or non-finite triangles (or bad indices) skipped

  // The floor estimate of the cell holding p or, where it has none, of the
  // nearest cell with one (p clamped to the grid); NaN if no cell has one.
  double FloorAt(const Eigen::Vector2d& p) const;
};

// The largest grid FlattenMesh makes, checked before anything is allocated.
constexpr std::size_t kMaxGridCells = 100'000'000;

// Throws std::invalid_argument for bad params or nothing to map, and
// std::length_error when the grid would exceed kMaxGridCells.
FlatMap FlattenMesh(const TriangleMesh& mesh, const std::vector<FurnitureBox>& furniture,
                    const FlattenParams& params);

}  // namespace evacsim::engine
