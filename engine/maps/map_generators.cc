#include "engine/maps/map_generators.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace evacsim::engine {

namespace {

using guidance::OccupancyGrid;

// Grids larger than this a side are refused (GenerateMaze).
constexpr double kMaxCells = 1 << 14;

// Uniform in [0, k), k > 0, by rejection: the same on every platform.
std::uint64_t Uniform(std::mt19937_64& rng, std::uint64_t k) {
  const std::uint64_t reject_below = (0 - k) % k;  // 2^64 mod k
  for (;;) {
    const std::uint64_t v = rng();
    if (v >= reject_below) return v % k;
  }
}

int Cells(double metres, double resolution, const char* name) {
  if (!std::isfinite(metres) || !(metres > 0.0)) {
    throw std::invalid_argument(std::string("GenerateMaze: ") + name + " must be positive");
  }
  const double cells = std::round(metres / resolution);
  if (cells > kMaxCells) {
    throw std::invalid_argument(std::string("GenerateMaze: ") + name + " is too many cells");
  }
  return std::max(1, static_cast<int>(cells));
}

// The walls of an n x n lattice. Wall k < n(n-1) joins (i, j) and (i+1, j)
// with k = j (n-1) + i; the others join (i, j) and (i, j+1), k - n(n-1) =
// j n + i.
class Lattice {
 public:
  explicit Lattice(int n) : n_(n), open_(std::size_t(2) * n * (n - 1), false) {}

  int n() const { return n_; }
  int walls() const { return static_cast<int>(open_.size()); }
  bool open(int k) const { return open_[k]; }
  void Open(int k) { open_[k] = true; }

  // The wall between (i, j) and its neighbour in direction d (0 +x, 1 +y,
  // 2 -x, 3 -y), or -1 at the lattice's edge.
  int WallOf(int i, int j, int d) const {
    const int h = n_ * (n_ - 1);
    switch (d) {
      case 0: return i + 1 < n_ ? j * (n_ - 1) + i : -1;
      case 1: return j + 1 < n_ ? h + j * n_ + i : -1;
      case 2: return i > 0 ? j * (n_ - 1) + i - 1 : -1;
      default: return j > 0 ? h + (j - 1) * n_ + i : -1;
    }
  }
  int Degree(int i, int j) const {
    int degree = 0;
    for (int d = 0; d < 4; ++d) {
      const int k = WallOf(i, j, d);
      degree += k >= 0 && open_[k];
    }
    return degree;
  }

 private:
  int n_;
  std::vector<bool> open_;
};

constexpr int kDx[4] = {1, 0, -1, 0};
constexpr int kDy[4] = {0, 1, 0, -1};

// The recursive backtracker, iteratively: from a random cell, step to a random
// unvisited neighbour, opening the wall, and back up when there is none.
void CarvePerfectMaze(std::mt19937_64& rng, Lattice* lattice) {
  const int n = lattice->n();
  std::vector<bool> visited(std::size_t(n) * n, false);
  std::vector<std::pair<int, int>> stack;
  const int start = static_cast<int>(Uniform(rng, std::uint64_t(n) * n));
  stack.emplace_back(start % n, start / n);
  visited[start] = true;
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    int choices[4];
    int count = 0;
    for (int d = 0; d < 4; ++d) {
      const int x = i + kDx[d], y = j + kDy[d];
      if (x >= 0 && y >= 0 && x < n && y < n && !visited[std::size_t(y) * n + x]) {
        choices[count++] = d;
      }
    }
    if (count == 0) {
      stack.pop_back();
      continue;
    }
    const int d = choices[Uniform(rng, count)];
    lattice->Open(lattice->WallOf(i, j, d));
    const int x = i + kDx[d], y = j + kDy[d];
    visited[std::size_t(y) * n + x] = true;
    stack.emplace_back(x, y);
  }
}

// Cells (i, j) in a random order.
std::vector<std::pair<int, int>> ShuffledCells(std::mt19937_64& rng, int n) {
  std::vector<std::pair<int, int>> cells;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) cells.emplace_back(i, j);
  }
  for (std::size_t k = cells.size(); k > 1; --k) std::swap(cells[k - 1], cells[Uniform(rng, k)]);
  return cells;
}

bool HasDegree(const Lattice& lattice, int degree) {
  for (int j = 0; j < lattice.n(); ++j) {
    for (int i = 0; i < lattice.n(); ++i) {
      if (lattice.Degree(i, j) == degree) return true;
    }
  }
  return false;
}

void AddLoops(std::mt19937_64& rng, Lattice* lattice) {
  const int n = lattice->n();
  std::vector<int> closed;
  for (int k = 0; k < lattice->walls(); ++k) {
    if (!lattice->open(k)) closed.push_back(k);
  }
  const std::size_t loops = std::min<std::size_t>(std::max(1, n * n / 16), closed.size());
  for (std::size_t m = 0; m < loops; ++m) {  // a partial Fisher-Yates shuffle
    std::swap(closed[m], closed[m + Uniform(rng, closed.size() - m)]);
    lattice->Open(closed[m]);
  }

  // A crossing, if the loops made none: open every wall of a cell away from
  // the edge, preferably a T-junction's last one.
  if (!HasDegree(*lattice, 4)) {
    const auto cells = ShuffledCells(rng, n);
    std::pair<int, int> chosen{-1, -1};
    for (const auto& [i, j] : cells) {
      if (i == 0 || j == 0 || i == n - 1 || j == n - 1) continue;
      if (chosen.first < 0 || lattice->Degree(i, j) == 3) chosen = {i, j};
      if (lattice->Degree(i, j) == 3) break;
    }
    for (int d = 0; d < 4; ++d) lattice->Open(lattice->WallOf(chosen.first, chosen.second, d));
  }
  // A T-junction, if there is none: a third way out of a cell off the
  // corners. Opening walls never lowers a degree, so the crossing stays.
  if (!HasDegree(*lattice, 3)) {
    for (const auto& [i, j] : ShuffledCells(rng, n)) {
      if ((i == 0 || i == n - 1) && (j == 0 || j == n - 1)) continue;
      if (lattice->Degree(i, j) > 2) continue;
      for (int d = 0; d < 4 && lattice->Degree(i, j) < 3; ++d) {
        const int k = lattice->WallOf(i, j, d);
        if (k >= 0) lattice->Open(k);
      }
      break;
    }
  }
}

void FillFree(OccupancyGrid* grid, int x0, int y0, int x1, int y1) {
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) grid->at(x, y) = OccupancyGrid::kFree;
  }
}

// A length in whole cells (at least 1), for the generator named `fn`.
int CellsOf(const char* fn, double metres, double resolution, const char* name) {
  if (!std::isfinite(resolution) || !(resolution > 0.0)) {
    throw std::invalid_argument(std::string(fn) + ": resolution must be positive");
  }
  if (!std::isfinite(metres) || !(metres > 0.0)) {
    throw std::invalid_argument(std::string(fn) + ": " + name + " must be positive");
  }
  const double cells = std::round(metres / resolution);
  if (cells > kMaxCells) {
    throw std::invalid_argument(std::string(fn) + ": " + name + " is too many cells");
  }
  return std::max(1, static_cast<int>(cells));
}

// Uniform in [lo, hi] (lo when hi < lo).
int UniformIn(std::mt19937_64& rng, int lo, int hi) {
  if (hi <= lo) return lo;
  return lo + static_cast<int>(Uniform(rng, std::uint64_t(hi - lo) + 1));
}

// An axis-aligned box of cells [x0, x1) x [y0, y1).
struct Box {
  int x0, y0, x1, y1;
};

bool BoxIs(const OccupancyGrid& grid, const Box& b, std::uint8_t value) {
  if (b.x0 < 0 || b.y0 < 0 || b.x1 > grid.width || b.y1 > grid.height) return false;
  for (int y = b.y0; y < b.y1; ++y) {
    for (int x = b.x0; x < b.x1; ++x) {
      if (grid.at(x, y) != value) return false;
    }
  }
  return true;
}

void FillBox(OccupancyGrid* grid, const Box& b, std::uint8_t value) {
  for (int y = std::max(0, b.y0); y < std::min(grid->height, b.y1); ++y) {
    for (int x = std::max(0, b.x0); x < std::min(grid->width, b.x1); ++x) grid->at(x, y) = value;
  }
}

// A room behind a wall `wall` thick on one long side of corridor `c`, with a
// door `door` wide through that wall, if the room and its walls fit in
// occupied space inside the grid. Returns whether it was carved.
bool TryRoom(std::mt19937_64& rng, const Box& c, int wall, int door, int min_side, int max_side,
             OccupancyGrid* grid) {
  const bool horizontal = c.x1 - c.x0 >= c.y1 - c.y0;
  const bool far_side = Uniform(rng, 2) == 1;  // north of a horizontal one, east of a vertical
  const int along = UniformIn(rng, min_side, max_side);
  const int depth = UniformIn(rng, min_side, max_side);
  const int lo = horizontal ? c.x0 : c.y0, hi = horizontal ? c.x1 : c.y1;
  if (hi - lo < along) return false;
  const int a0 = UniformIn(rng, lo, hi - along);
  const int d = UniformIn(rng, a0, a0 + along - door);
  // In the corridor's frame: u along it, v across, the room beyond the wall.
  int v0, v1, wall0, wall1;
  if (far_side) {
    wall0 = horizontal ? c.y1 : c.x1;
    wall1 = wall0 + wall;
    v0 = wall1;
    v1 = v0 + depth;
  } else {
    wall1 = horizontal ? c.y0 : c.x0;
    wall0 = wall1 - wall;
    v1 = wall0;
    v0 = v1 - depth;
  }
  const auto make = [&](int u0, int u1, int w0, int w1) {
    return horizontal ? Box{u0, w0, u1, w1} : Box{w0, u0, w1, u1};
  };
  const Box room = make(a0, a0 + along, v0, v1);
  const Box walled = make(a0 - wall, a0 + along + wall, std::min(v0, wall0) - (far_side ? 0 : wall),
                          std::max(v1, wall1) + (far_side ? wall : 0));
  if (!BoxIs(*grid, walled, OccupancyGrid::kOccupied)) return false;
  FillBox(grid, room, OccupancyGrid::kFree);
  FillBox(grid, make(d, d + door, wall0, wall1), OccupancyGrid::kFree);
  return true;
}

}  // namespace

bool FreeSpaceIsConnected(const OccupancyGrid& grid) {
  const std::size_t size = grid.cells.size();
  std::size_t start = 0, free = 0;
  for (std::size_t k = 0; k < size; ++k) {
    if (grid.cells[k] != OccupancyGrid::kFree) continue;
    if (free++ == 0) start = k;
  }
  if (free == 0) return false;
  std::vector<bool> seen(size, false);
  std::vector<std::size_t> stack{start};
  seen[start] = true;
  std::size_t reached = 0;
  while (!stack.empty()) {
    const std::size_t k = stack.back();
    stack.pop_back();
    ++reached;
    const int x = static_cast<int>(k % grid.width), y = static_cast<int>(k / grid.width);
    for (int d = 0; d < 4; ++d) {
      const int nx = x + kDx[d], ny = y + kDy[d];
      if (!grid.Free(nx, ny)) continue;
      const std::size_t m = std::size_t(ny) * grid.width + nx;
      if (!seen[m]) seen[m] = true, stack.push_back(m);
    }
  }
  return reached == free;
}

OccupancyGrid GenerateSimple(std::uint64_t seed, double size_m, double resolution) {
  const char* fn = "GenerateSimple";
  const int n = CellsOf(fn, size_m, resolution, "size_m");
  if (!(size_m >= 30.0)) throw std::invalid_argument("GenerateSimple: size_m must be at least 30");
  const auto m = [&](double metres) { return CellsOf(fn, metres, resolution, "a length"); };
  const auto f = [&](double fraction) { return static_cast<int>(fraction * n); };
  const int wall = m(0.3), corridor = m(3.0), half = corridor / 2, door = m(1.2);

  std::mt19937_64 rng(seed);
  // Corridor centre lines: the Z (west part at y_a, the turn north or south
  // at x_b, east part at y_c), and a branch off each of its parts.
  const bool north = Uniform(rng, 2) == 0;
  int y_a = UniformIn(rng, f(0.22), f(0.32));
  int y_c = UniformIn(rng, f(0.68), f(0.78));
  const int x_b = UniformIn(rng, f(0.45), f(0.60));
  const int x_d = UniformIn(rng, f(0.12), f(0.25));
  int y_e = UniformIn(rng, f(0.50), f(0.58));
  const int x_g = UniformIn(rng, f(0.75), f(0.88));
  int y_h = UniformIn(rng, f(0.42), f(0.50));
  const int len_1 = UniformIn(rng, m(8.0), m(14.0));
  const int len_2 = UniformIn(rng, m(8.0), m(14.0));
  const int len_3 = UniformIn(rng, m(6.0), m(12.0));
  if (!north) {  // mirror the layout in y
    for (int* y : {&y_a, &y_c, &y_e, &y_h}) *y = n - 1 - *y;
  }
  const auto h = [&](int x0, int x1, int y) { return Box{x0, y - half, x1, y - half + corridor}; };
  const auto v = [&](int x, int y0, int y1) {
    return Box{x - half, std::min(y0, y1), x - half + corridor, std::max(y0, y1)};
  };
  const int e1 = std::max(x_d + half + m(3.0), std::min(x_d + len_1, x_b - half - m(4.0)));
  const int w2 = std::min(x_g - half - m(3.0), std::max(x_g - len_2, x_b + half + m(4.0)));
  const std::vector<Box> corridors = {
      h(wall, x_b + half + len_3, y_a),                              // west part, on past the turn
      v(x_b, std::min(y_a, y_c) - half, std::max(y_a, y_c) + half),  // the turn
      h(x_b - half, n - wall, y_c),                                  // east part
      v(x_d, y_a, y_e + (north ? half : -half)),                     // branch off the west part
      h(x_d - half, e1, y_e),                                        // and its turn east
      v(x_g, y_c, y_h + (north ? -half : half)),                     // branch off the east part
      h(w2, x_g + half, y_h),                                        // and its turn west
  };

  OccupancyGrid grid(n, n, resolution, Eigen::Vector2d::Zero(), OccupancyGrid::kOccupied);
  for (const Box& c : corridors) FillBox(&grid, c, OccupancyGrid::kFree);
  const int attempts = 60 * static_cast<int>(corridors.size());
  for (int k = 0; k < attempts; ++k) {
    const Box& c = corridors[Uniform(rng, corridors.size())];
    TryRoom(rng, c, wall, door, m(4.0), m(10.0), &grid);
  }
  return grid;
}

OccupancyGrid GenerateForest(std::uint64_t seed, double size_m, double resolution) {
  const char* fn = "GenerateForest";
  const int n = CellsOf(fn, size_m, resolution, "size_m");
  if (!(size_m >= 10.0)) throw std::invalid_argument("GenerateForest: size_m must be at least 10");
  const auto m = [&](double metres) { return CellsOf(fn, metres, resolution, "a length"); };
  const int wall = m(0.3), gap = m(1.5);
  const int target = static_cast<int>(size_m * size_m / 40.0);

  OccupancyGrid grid(n, n, resolution, Eigen::Vector2d::Zero(), OccupancyGrid::kFree);
  FillBox(&grid, Box{0, 0, n, wall}, OccupancyGrid::kOccupied);
  FillBox(&grid, Box{0, n - wall, n, n}, OccupancyGrid::kOccupied);
  FillBox(&grid, Box{0, 0, wall, n}, OccupancyGrid::kOccupied);
  FillBox(&grid, Box{n - wall, 0, n, n}, OccupancyGrid::kOccupied);

  std::mt19937_64 rng(seed);
  std::vector<std::size_t> drawn;
  int placed = 0;
  for (int attempt = 0; attempt < 200 * target && placed < target; ++attempt) {
    const std::uint64_t kind = Uniform(rng, 10);  // 0-3 disc, 4-7 rectangle, 8-9 elongated
    int sx, sy, r = 0;
    if (kind < 4) {
      r = UniformIn(rng, m(0.3), m(1.5));
      sx = sy = 2 * r + 1;
    } else if (kind < 8) {
      sx = UniformIn(rng, m(0.6), m(3.0));
      sy = UniformIn(rng, m(0.6), m(3.0));
    } else {
      sx = UniformIn(rng, m(0.6), m(1.0));
      sy = UniformIn(rng, m(4.0), m(8.0));
      if (Uniform(rng, 2) == 1) std::swap(sx, sy);
    }
    const int lo = wall + gap;
    if (n - lo - sx < lo || n - lo - sy < lo) continue;
    const int x0 = UniformIn(rng, lo, n - lo - sx), y0 = UniformIn(rng, lo, n - lo - sy);
    if (!BoxIs(grid, Box{x0 - gap, y0 - gap, x0 + sx + gap, y0 + sy + gap}, OccupancyGrid::kFree)) {
      continue;
    }
    drawn.clear();
    for (int y = y0; y < y0 + sy; ++y) {
      for (int x = x0; x < x0 + sx; ++x) {
        if (kind < 4) {
          const int dx = x - (x0 + r), dy = y - (y0 + r);
          if (dx * dx + dy * dy > r * r) continue;
        }
        grid.at(x, y) = OccupancyGrid::kOccupied;
        drawn.push_back(std::size_t(y) * n + x);
      }
    }
    if (FreeSpaceIsConnected(grid)) {
      ++placed;
    } else {  // it split the free space: take it out again
      for (const std::size_t k : drawn) grid.cells[k] = OccupancyGrid::kFree;
    }
  }
  return grid;
}

OccupancyGrid GenerateMaze(std::uint64_t seed, double size_m, double resolution, double corridor_m,
                           double wall_m) {
  if (!std::isfinite(resolution) || !(resolution > 0.0)) {
    throw std::invalid_argument("GenerateMaze: resolution must be positive");
  }
  const int size = Cells(size_m, resolution, "size_m");
  const int corridor = Cells(corridor_m, resolution, "corridor_m");
  const int wall = Cells(wall_m, resolution, "wall_m");
  const int pitch = corridor + wall;
  const int n = (size - wall) / pitch;
  if (n < 3) {
    throw std::invalid_argument("GenerateMaze: size_m holds fewer than 3 corridors of corridor_m");
  }
  const int offset = (size - (n * pitch + wall)) / 2;

  std::mt19937_64 rng(seed);
  Lattice lattice(n);
  CarvePerfectMaze(rng, &lattice);
  AddLoops(rng, &lattice);

  OccupancyGrid grid(size, size, resolution, Eigen::Vector2d::Zero(), OccupancyGrid::kOccupied);
  const auto start = [&](int i) { return offset + wall + i * pitch; };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      FillFree(&grid, start(i), start(j), start(i) + corridor, start(j) + corridor);
      const int east = lattice.WallOf(i, j, 0);
      if (east >= 0 && lattice.open(east)) {
        FillFree(&grid, start(i) + corridor, start(j), start(i + 1), start(j) + corridor);
      }
      const int north = lattice.WallOf(i, j, 1);
      if (north >= 0 && lattice.open(north)) {
        FillFree(&grid, start(i), start(j) + corridor, start(i) + corridor, start(j + 1));
      }
    }
  }
  return grid;
}

}  // namespace evacsim::engine
