#include "engine/map_generators.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/atomic_file.h"

namespace evacsim::engine {

namespace {

namespace fs = std::filesystem;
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

std::string Shortest(double value) {
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

}  // namespace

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

void WritePgmMap(const OccupancyGrid& grid, const fs::path& yaml_path) {
  if (grid.width <= 0 || grid.height <= 0 ||
      grid.cells.size() != std::size_t(grid.width) * std::size_t(grid.height)) {
    throw std::invalid_argument("WritePgmMap: the grid's cells do not match its size");
  }
  if (!std::isfinite(grid.resolution) || !(grid.resolution > 0.0) ||
      !std::isfinite(grid.origin.x()) || !std::isfinite(grid.origin.y())) {
    throw std::invalid_argument("WritePgmMap: the grid's resolution or origin is invalid");
  }
  if (yaml_path.filename().empty() || yaml_path.stem().empty()) {
    throw std::invalid_argument("WritePgmMap: '" + yaml_path.string() + "' names no file");
  }
  const std::string image_name = yaml_path.stem().string() + ".pgm";

  std::string pgm =
      "P5\n" + std::to_string(grid.width) + " " + std::to_string(grid.height) + "\n255\n";
  const std::size_t header = pgm.size();
  pgm.resize(header + grid.cells.size());
  for (int r = 0; r < grid.height; ++r) {
    const int y = grid.height - 1 - r;  // image row 0 is the top
    for (int x = 0; x < grid.width; ++x) {
      const std::uint8_t cell = grid.at(x, y);
      const unsigned char value = cell == OccupancyGrid::kFree       ? 254
                                  : cell == OccupancyGrid::kOccupied ? 0
                                                                     : 205;
      pgm[header + std::size_t(r) * grid.width + x] = static_cast<char>(value);
    }
  }

  std::string quoted = "\"";  // a double-quoted YAML string
  for (const char ch : image_name) {
    if (ch == '"' || ch == '\\') quoted += '\\';
    quoted += ch;
  }
  quoted += '"';
  const std::string yaml =
      "image: " + quoted + "\nmode: trinary\nresolution: " + Shortest(grid.resolution) +
      "\norigin: [" + Shortest(grid.origin.x()) + ", " + Shortest(grid.origin.y()) +
      ", 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  WriteFileAtomically(yaml_path.parent_path() / image_name, pgm);
  WriteFileAtomically(yaml_path, yaml);
}

}  // namespace evacsim::engine
