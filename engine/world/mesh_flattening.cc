#include "engine/world/mesh_flattening.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "engine/common/check_parameter.h"

namespace evacsim::engine {
namespace {

using guidance::OccupancyGrid;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Geometry down to this below the estimated floor is still floor: the
// scan's noise and the floor's bumps between tile centres.
constexpr double kFloorDepthM = 0.15;
// Twice a triangle's area below this (m^2) is no triangle.
constexpr double kMinDoubleArea = 1e-12;

struct GridShape {
  Eigen::Vector2d origin;
  double cell_m;
  int width, height;
};

std::vector<Triangle3d> ValidTriangles(const TriangleMesh& mesh, int* dropped) {
  std::vector<Triangle3d> out;
  out.reserve(mesh.triangles.size());
  const int n = int(mesh.vertices.size());
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    if ((tri.array() < 0).any() || (tri.array() >= n).any()) {
      ++*dropped;
      continue;
    }
    const Triangle3d t = {mesh.vertices[tri[0]].cast<double>(),
                          mesh.vertices[tri[1]].cast<double>(),
                          mesh.vertices[tri[2]].cast<double>()};
    const bool finite = t[0].allFinite() && t[1].allFinite() && t[2].allFinite();
    if (!finite || !((t[1] - t[0]).cross(t[2] - t[0]).norm() > kMinDoubleArea)) {
      ++*dropped;
      continue;
    }
    out.push_back(t);
  }
  return out;
}

Eigen::AlignedBox2d MapBounds(const std::vector<Triangle3d>& triangles,
                              const FlattenParams& params) {
  if (!params.bounds.isEmpty()) return params.bounds;
  Eigen::AlignedBox2d box;
  for (const Triangle3d& t : triangles) {
    for (const Eigen::Vector3d& v : t) box.extend(v.head<2>());
  }
  if (box.isEmpty()) {
    throw std::invalid_argument("bounds is empty and the mesh has no valid triangle to map");
  }
  return box;
}

// The grid's size, checked against kMaxGridCells in floating point before
// anything of that size exists.
GridShape CheckedShape(const Eigen::AlignedBox2d& bounds, double cell_m) {
  const double w = std::max(1.0, std::ceil(bounds.sizes().x() / cell_m - 1e-9));
  const double h = std::max(1.0, std::ceil(bounds.sizes().y() / cell_m - 1e-9));
  if (!(w * h <= double(kMaxGridCells))) {
    std::ostringstream what;
    what << std::fixed << std::setprecision(0) << "flattened grid of " << w << " x " << h << " = "
         << w * h << " cells exceeds kMaxGridCells = " << kMaxGridCells;
    throw std::length_error(what.str());
  }
  return {bounds.min(), cell_m, int(w), int(h)};
}

// The floor estimate at each cell's centre, interpolated once per cell and
// looked up for each vertex (three interpolations per triangle cost more).
struct CellFloor {
  GridShape grid;
  double level;
  std::vector<float> z;  // as the grid's cells, NaN where no floor

  // The cell holding p, or the nearest one within a cell of the grid; NaN
  // beyond.
  double At(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d q = (p - grid.origin) / grid.cell_m;
    const int x = int(std::floor(q.x())), y = int(std::floor(q.y()));
    if (x < -1 || y < -1 || x > grid.width || y > grid.height) return kNaN;
    return z[std::size_t(std::clamp(y, 0, grid.height - 1)) * grid.width +
             std::clamp(x, 0, grid.width - 1)];
  }
};

CellFloor SampleFloor(const FloorHeight& floor, const GridShape& grid) {
  CellFloor out{grid, floor.level(), std::vector<float>(std::size_t(grid.width) * grid.height)};
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const Eigen::Vector2d center = grid.origin + grid.cell_m * Eigen::Vector2d(x + 0.5, y + 0.5);
      out.z[std::size_t(y) * grid.width + x] = float(floor.At(center));
    }
  }
  return out;
}

// A polygon vertex: its xy and its height above the local floor.
struct Vertex {
  double x, y, h;
};
// A triangle clipped by two slabs has at most 5 vertices.
struct Polygon {
  std::array<Vertex, 8> v;
  int n = 0;
};

// Sutherland-Hodgman against h >= bound (keep_above) or h <= bound. The
// height above the floor is linear over the triangle, so this is the exact
// part of it in the slab.
Polygon ClipHeight(const Polygon& in, double bound, bool keep_above) {
  Polygon out;
  const auto inside = [&](const Vertex& p) { return keep_above ? p.h >= bound : p.h <= bound; };
  for (int i = 0; i < in.n; ++i) {
    const Vertex& a = in.v[i];
    const Vertex& b = in.v[(i + 1) % in.n];
    if (inside(a)) out.v[out.n++] = a;
    if (inside(a) != inside(b)) {
      const double s = (bound - a.h) / (b.h - a.h);
      out.v[out.n++] = {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), bound};
    }
  }
  return out;
}

// Marks every cell the convex polygon touches, edges included: row by row,
// the polygon's x extent within the row's strip is that of its edges
// clipped to the strip. A vertical wall projects to a segment, and still
// gives a 4-connected line of cells.
void FillConservative(const Polygon& poly, const GridShape& grid, cv::Mat* mask) {
  if (poly.n == 0) return;
  double y_min = poly.v[0].y, y_max = y_min;
  for (int i = 1; i < poly.n; ++i) {
    y_min = std::min(y_min, poly.v[i].y);
    y_max = std::max(y_max, poly.v[i].y);
  }
  const double inv = 1.0 / grid.cell_m;
  const int r0 = std::max(0, int(std::floor((y_min - grid.origin.y()) * inv)));
  const int r1 = std::min(grid.height - 1, int(std::floor((y_max - grid.origin.y()) * inv)));
  for (int r = r0; r <= r1; ++r) {
    const double ya = grid.origin.y() + r * grid.cell_m, yb = ya + grid.cell_m;
    double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
    for (int i = 0; i < poly.n; ++i) {
      const Vertex& a = poly.v[i];
      const Vertex& b = poly.v[(i + 1) % poly.n];
      const double lo = std::max(ya, std::min(a.y, b.y)), hi = std::min(yb, std::max(a.y, b.y));
      if (lo > hi) continue;
      if (a.y == b.y) {
        x_min = std::min({x_min, a.x, b.x});
        x_max = std::max({x_max, a.x, b.x});
        continue;
      }
      const double xl = a.x + (lo - a.y) / (b.y - a.y) * (b.x - a.x);
      const double xh = a.x + (hi - a.y) / (b.y - a.y) * (b.x - a.x);
      x_min = std::min({x_min, xl, xh});
      x_max = std::max({x_max, xl, xh});
    }
    if (x_min > x_max) continue;
    const int c0 = std::max(0, int(std::floor((x_min - grid.origin.x()) * inv)));
    const int c1 = std::min(grid.width - 1, int(std::floor((x_max - grid.origin.x()) * inv)));
    if (c0 <= c1) std::fill(mask->ptr<uchar>(r) + c0, mask->ptr<uchar>(r) + c1 + 1, uchar(1));
  }
}

// Bisects a triangle at its longest edge in xy until no edge is longer than
// max_edge_m, so that the floor under it is close to linear. Bounded by the
// grid: the pieces are no smaller than the floor's tiles, so their number is
// of the order of the triangle's xy area (or, for a vertical wall, its
// length) in tiles, whatever the mesh.
template <typename Visit>
void SplitByXyEdge(const Triangle3d& t, double max_edge_m, Visit&& visit) {
  const double max2 = max_edge_m * max_edge_m;
  const auto edge2 = [](const Triangle3d& p, int i) {
    return (p[(i + 1) % 3] - p[i]).head<2>().squaredNorm();
  };
  // A scan's triangles are small: no stack for them.
  if (edge2(t, 0) <= max2 && edge2(t, 1) <= max2 && edge2(t, 2) <= max2) {
    visit(t);
    return;
  }
  std::vector<Triangle3d> stack = {t};
  while (!stack.empty()) {
    const Triangle3d piece = stack.back();
    stack.pop_back();
    int longest = 0;
    double longest2 = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double l2 = edge2(piece, i);
      if (l2 > longest2) longest2 = l2, longest = i;
    }
    if (longest2 <= max2) {
      visit(piece);
      continue;
    }
    const Eigen::Vector3d& a = piece[longest];
    const Eigen::Vector3d& b = piece[(longest + 1) % 3];
    const Eigen::Vector3d& c = piece[(longest + 2) % 3];
    const Eigen::Vector3d m = 0.5 * (a + b);
    stack.push_back({a, m, c});
    stack.push_back({m, b, c});
  }
}

// The piece with each vertex's height above the floor under it. A vertex
// over no floor (a wall's outer face past the last floor tile) takes the
// others' floor; a piece over none at all (a wall beside a void or a high
// platform, something outside) is measured from the dominant level.
Polygon AboveFloor(const Triangle3d& t, const CellFloor& floor) {
  std::array<double, 3> f;
  double sum = 0.0;
  int known = 0;
  for (int i = 0; i < 3; ++i) {
    f[i] = floor.At(t[i].head<2>());
    if (!std::isnan(f[i])) sum += f[i], ++known;
  }
  const double fallback = known > 0 ? sum / known : floor.level;
  Polygon out;
  out.n = 3;
  for (int i = 0; i < 3; ++i) {
    out.v[i] = {t[i].x(), t[i].y(), t[i].z() - (std::isnan(f[i]) ? fallback : f[i])};
  }
  return out;
}

struct Masks {
  cv::Mat occupied, floor;  // CV_8U, 1 where set; row y is the grid's row y
};

// Each triangle's part in the obstacle band marks the cells under it
// occupied, its part at floor level marks them floor.
// The part of t over `area` in the plane, as a fan of triangles: a ground
// plane kilometres wide is split only where the map is, not all over.
std::vector<Triangle3d> ClipToArea(const Triangle3d& t, const Eigen::AlignedBox2d& area) {
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector3d& v : t) box.extend(v.head<2>());
  if (!box.intersects(area)) return {};
  if (area.contains(box)) return {t};
  std::vector<Eigen::Vector3d> poly(t.begin(), t.end());
  for (int axis = 0; axis < 2; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      const double bound = sign > 0 ? area.min()[axis] : area.max()[axis];
      std::vector<Eigen::Vector3d> out;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Eigen::Vector3d& a = poly[i];
        const Eigen::Vector3d& b = poly[(i + 1) % poly.size()];
        const double da = sign * (a[axis] - bound), db = sign * (b[axis] - bound);
        if (da >= 0) out.push_back(a);
        if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
      }
      poly = std::move(out);
      if (poly.size() < 3) return {};
    }
  }
  std::vector<Triangle3d> fan;
  for (std::size_t i = 1; i + 1 < poly.size(); ++i) fan.push_back({poly[0], poly[i], poly[i + 1]});
  return fan;
}

void SliceTriangles(const std::vector<Triangle3d>& triangles, const CellFloor& floor,
                    const GridShape& grid, const FlattenParams& params, Masks* masks) {
  const double max_edge = std::max(params.floor.tile_m, params.cell_m);
  const auto slice = [&](const Triangle3d& piece) {
    const Polygon p = AboveFloor(piece, floor);
    FillConservative(ClipHeight(ClipHeight(p, params.band_low_m, true), params.band_high_m, false),
                     grid, &masks->occupied);
    FillConservative(ClipHeight(ClipHeight(p, -kFloorDepthM, true), params.band_low_m, false), grid,
                     &masks->floor);
  };
  const Eigen::AlignedBox2d area(
      grid.origin, grid.origin + grid.cell_m * Eigen::Vector2d(grid.width, grid.height));
  for (const Triangle3d& t : triangles) {
    for (const Triangle3d& part : ClipToArea(t, area)) SplitByXyEdge(part, max_edge, slice);
  }
}

// A box whose height range meets the band marks its footprint occupied.
void MarkFurniture(const std::vector<FurnitureBox>& furniture, const CellFloor& floor,
                   const GridShape& grid, const FlattenParams& params, cv::Mat* occupied) {
  for (const FurnitureBox& box : furniture) {
    const double f = floor.At(box.center.head<2>());
    const double base = std::isnan(f) ? floor.level : f;
    const double bottom = box.center.z() - box.half_extents.z() - base;
    const double top = box.center.z() + box.half_extents.z() - base;
    if (!(top >= params.band_low_m && bottom <= params.band_high_m) || std::isnan(base)) continue;
    const Eigen::Rotation2Dd turn(box.yaw);
    Polygon footprint;
    for (const Eigen::Vector2d& corner : {Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1),
                                          Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1)}) {
      const Eigen::Vector2d p =
          box.center.head<2>() + turn * corner.cwiseProduct(box.half_extents.head<2>());
      footprint.v[footprint.n++] = {p.x(), p.y(), 0.0};
    }
    FillConservative(footprint, grid, occupied);
  }
}

// A morphological closing with a disc `width_m` across: fills the gaps
// narrower than it and leaves wider ones.
void CloseNarrowerThan(double width_m, double cell_m, cv::Mat* mask) {
  int k = int(std::ceil(width_m / cell_m - 1e-9));
  if (k % 2 == 0) ++k;
  if (k < 3) return;
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k));
  cv::morphologyEx(*mask, *mask, cv::MORPH_CLOSE, disc);
}

// Holes in the floor narrower than a person are scan gaps; gaps between
// obstacles narrower than min_passage_m are holes in walls, not doors. An
// obstacle stands on floor, so the floor's holes are closed with them.
void CloseGaps(const FlattenParams& params, Masks* masks) {
  cv::bitwise_or(masks->floor, masks->occupied, masks->floor);
  CloseNarrowerThan(params.floor_hole_m, params.cell_m, &masks->floor);
  CloseNarrowerThan(params.min_passage_m, params.cell_m, &masks->occupied);
}

// Occupied where something is in the band, else unknown where no floor,
// else free. An obstacle over no floor estimate (beside a void) is still
// an obstacle: the planner must see the wall, whatever stands behind it.
FlatMap Classify(const GridShape& shape, const CellFloor& floor, const Masks& masks) {
  FlatMap out;
  out.grid =
      OccupancyGrid(shape.width, shape.height, shape.cell_m, shape.origin, OccupancyGrid::kUnknown);
  out.floor_z.assign(out.grid.cells.size(), float(kNaN));
  for (int y = 0; y < shape.height; ++y) {
    const uchar* occupied = masks.occupied.ptr<uchar>(y);
    const uchar* on_floor = masks.floor.ptr<uchar>(y);
    for (int x = 0; x < shape.width; ++x) {
      const float f = floor.z[std::size_t(y) * shape.width + x];
      if (!occupied[x] && (std::isnan(f) || !on_floor[x])) continue;
      out.grid.at(x, y) = occupied[x] ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
      out.floor_z[std::size_t(y) * shape.width + x] = f;
    }
  }
  return out;
}

// Under MissingFloor::kFree (or kAuto with under half the area known), the
// whole area is floor, at the floor level where there is no estimate.
void FillMissingFloor(MissingFloor policy, double lowest_z, CellFloor* floor, Masks* masks) {
  std::size_t known = 0;
  for (float z : floor->z) known += std::isnan(z) ? 0 : 1;
  const bool fill = policy == MissingFloor::kFree ||
                    (policy == MissingFloor::kAuto && 2 * known < floor->z.size());
  if (!fill) return;
  const double level = std::isnan(floor->level) ? lowest_z : floor->level;
  for (float& z : floor->z) {
    if (std::isnan(z)) z = float(level);
  }
  masks->floor.setTo(1);
}

double LowestZ(const std::vector<Triangle3d>& triangles) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const Triangle3d& t : triangles) {
    for (const Eigen::Vector3d& v : t) lowest = std::min(lowest, v.z());
  }
  return lowest;
}

}  // namespace

void FlattenParams::Validate() const {
  CheckParameter("flatten cell_m", cell_m, cell_m > 0.0);
  CheckParameter("flatten band_low_m", band_low_m, band_low_m >= 0.0);
  CheckParameter("flatten band_high_m", band_high_m, band_high_m > band_low_m);
  CheckParameter("flatten min_passage_m", min_passage_m, min_passage_m >= 0.0);
  CheckParameter("flatten floor_hole_m", floor_hole_m, floor_hole_m >= 0.0);
  if (!bounds.isEmpty() && !(bounds.min().allFinite() && bounds.max().allFinite())) {
    throw std::invalid_argument("flatten bounds is invalid (not finite)");
  }
  floor.Validate();
}

double FlatMap::FloorAt(const Eigen::Vector2d& p) const {
  if (grid.width == 0 || grid.height == 0) return kNaN;
  const Eigen::Vector2i c = grid.CellOf(p);
  const int cx = std::clamp(c.x(), 0, grid.width - 1), cy = std::clamp(c.y(), 0, grid.height - 1);
  // Ring by ring outwards: the first ring holding an estimate.
  for (int r = 0; r < std::max(grid.width, grid.height); ++r) {
    for (int y = cy - r; y <= cy + r; ++y) {
      const int step = (y == cy - r || y == cy + r) ? 1 : 2 * r;
      for (int x = cx - r; x <= cx + r; x += std::max(step, 1)) {
        if (!grid.InBounds(x, y)) continue;
        const float f = floor_z[std::size_t(y) * grid.width + x];
        if (!std::isnan(f)) return f;
      }
    }
  }
  return kNaN;
}

FlatMap FlattenMesh(const TriangleMesh& mesh, const std::vector<FurnitureBox>& furniture,
                    const FlattenParams& params) {
  params.Validate();
  int dropped = 0;
  const std::vector<Triangle3d> triangles = ValidTriangles(mesh, &dropped);
  const Eigen::AlignedBox2d bounds = MapBounds(triangles, params);
  const GridShape shape = CheckedShape(bounds, params.cell_m);
  CellFloor floor = SampleFloor(FloorHeight::Estimate(triangles, bounds, params.floor), shape);

  Masks masks{cv::Mat::zeros(shape.height, shape.width, CV_8U),
              cv::Mat::zeros(shape.height, shape.width, CV_8U)};
  FillMissingFloor(params.missing_floor, LowestZ(triangles), &floor, &masks);
  SliceTriangles(triangles, floor, shape, params, &masks);
  MarkFurniture(furniture, floor, shape, params, &masks.occupied);
  CloseGaps(params, &masks);

  FlatMap out = Classify(shape, floor, masks);
  out.dropped_degenerate = dropped;
  return out;
}

}  // namespace evacsim::engine
