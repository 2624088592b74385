// The messiness levels of the paper's 3D validation (Sec. IV-C): furniture
// placed from the seed. Zero: none. Medium: tables, chairs, shelves, plants
// and boxes that block views but cut no pathway. High: as medium, and two
// of the four pathways fully blocked.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/world/triangle_mesh.h"
#include "guidance/mapping/occupancy_grid.h"

namespace evacsim::engine {

enum class Messiness { kZero, kMedium, kHigh };
const char* ToString(Messiness level);
// Accepts zero, medium and high.
bool ParseMessiness(const std::string& text, Messiness* level);

// Where a building takes furniture (the scene's world.furniture).
struct FurnitureLayout {
  int count = 0;                                       // pieces at medium and high
  std::vector<Eigen::AlignedBox2d> zones;              // where pieces may stand
  std::vector<std::vector<Eigen::Vector2d>> pathways;  // centre polylines, start to exit
  double clear_width_m = 1.6;                          // medium keeps this clear about each pathway
  std::vector<Eigen::AlignedBox2d> blocks;             // per pathway: what high fills to close it
  std::vector<Eigen::Vector2d> keep_clear;             // the starts and the exit, 1.5 m about each
};

// The pieces for `level`, each standing on `floor_z(x, y)`, in free cells of
// `bare` (the flattened building without furniture). The same layout, level,
// grid and seed give the same pieces with the same standard library (the
// distributions are libstdc++'s). High closes two blocks drawn from the
// seed (layout.blocks needs at least two).
std::vector<FurnitureBox> PlaceFurniture(
    const FurnitureLayout& layout, Messiness level, std::uint64_t seed,
    const guidance::OccupancyGrid& bare,
    const std::function<double(const Eigen::Vector2d&)>& floor_z,
    std::vector<int>* blocked_pathways = nullptr);

}  // namespace evacsim::engine
