// Maps made in code: deterministic test and benchmark worlds (WritePgmMap in
// map_server.h saves any grid as a ROS map_server map).
#pragma once

#include <cstdint>

#include "guidance/mapping/occupancy_grid.h"

namespace evacsim::engine {

// A maze like the paper's Maze environment: size_m x size_m metres of
// corridors corridor_m wide between walls wall_m thick, on a square lattice.
// It depends only on its arguments: std::mt19937_64(seed) is its only source
// of randomness, drawn without std::uniform_int_distribution so the maze is
// the same with every standard library.
//
// Layout, in cells (lengths rounded to whole cells, at least 1): the grid is
// N = round(size_m / resolution) cells square with its origin at (0, 0). With
// c corridor and w wall cells and pitch p = c + w, the lattice has
// n = (N - w) / p corridor cells a side; it spans L = n p + w cells and starts
// at offset o = (N - L) / 2 on both axes. Lattice cell (i, j) is the free
// square [o + w + i p, o + w + i p + c) along x (and j along y); between two
// neighbours there is a wall w cells thick, or an opening as wide as the
// corridor. Everything outside the lattice's outer wall is occupied too, so
// the outer wall is closed.
//
// The maze is a perfect maze (recursive backtracker, a depth-first search on
// the lattice) with max(1, n^2 / 16) further walls opened at random, which
// makes loops. It always has a T-junction (a cell open on three sides) and a
// crossing (open on all four): if the random openings made none, more walls
// are opened to make one. Dead ends and quarter turns come with the DFS.
//
// Throws std::invalid_argument for a non-finite or non-positive argument or
// a lattice of fewer than 3 x 3 corridor cells.
guidance::OccupancyGrid GenerateMaze(std::uint64_t seed, double size_m = 54.0,
                                     double resolution = 0.1, double corridor_m = 3.0,
                                     double wall_m = 0.3);

// An office-like floor like the paper's Simple environment: size_m x size_m
// metres, with a closed outer wall 0.3 m thick. Corridors 3 m wide run from
// the west side to the east side in a Z (east, a quarter turn north or south,
// east again), with two side corridors branching off it, each with a quarter
// turn of its own. Rooms 4 to 10 m a side line the corridors behind walls
// 0.3 m thick, each with one door 1.2 m wide onto its corridor. Everything
// else is occupied; every free cell is 4-connected to every other.
//
// The grid is N = round(size_m / resolution) cells square with its origin at
// (0, 0); lengths in metres are rounded to whole cells. Like GenerateMaze it
// depends only on its arguments (std::mt19937_64(seed), no std
// distributions). Throws std::invalid_argument for a non-finite or
// non-positive argument or size_m below 30 m.
guidance::OccupancyGrid GenerateSimple(std::uint64_t seed, double size_m = 54.0,
                                       double resolution = 0.1);

// A forest like the paper's Forest environment: size_m x size_m metres inside
// a closed outer wall 0.3 m thick, with scattered obstacles of different
// shapes and sizes: discs (radius 0.3 to 1.5 m), rectangles (0.6 to 3 m a
// side) and elongated blocks (0.6 to 1 m by 4 to 8 m, along x or y). Each is
// at least 1.5 m (bounding box to bounding box) from the others and the outer
// wall, and one that would split the free space (checked by a 4-connected
// flood fill) is taken out again, so the free space is one 4-connected
// region. Up to size_m^2 / 40 obstacles are placed (72 for 54 m).
//
// Grid, determinism and errors as GenerateSimple (size_m at least 10 m).
guidance::OccupancyGrid GenerateForest(std::uint64_t seed, double size_m = 54.0,
                                       double resolution = 0.1);

// Whether the free cells of `grid` form one 4-connected region (false when
// there is none).
bool FreeSpaceIsConnected(const guidance::OccupancyGrid& grid);

}  // namespace evacsim::engine
