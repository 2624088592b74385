#include "engine/world/floor_height.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include "engine/common/check_parameter.h"

namespace evacsim::engine {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The level histogram's bin: finer than the floor's bumps would split one
// floor into several modes, coarser would merge a floor with a low dais.
constexpr double kLevelBinM = 0.05;
// A mode is strong with at least this share of the strongest one's area: a
// ceiling over the whole floor must not win over it, a few desk tops below
// the floor's area must not be a floor.
constexpr double kStrongModeShare = 0.3;
// Within a tile, the floor is the surface at most this above the tile's
// lowest samples: a first stair tread 0.17 m up in the same tile is not.
constexpr double kSurfaceThicknessM = 0.1;
// The share of a tile's sample area below which the lowest samples are noise.
constexpr double kLowQuantile = 0.05;
// A tile this far from the median of its neighbours is an outlier.
constexpr double kOutlierM = 0.05;

// One height sample of a horizontal surface, weighted by its area.
struct Sample {
  std::size_t tile;
  float z;
  float weight;
};

struct TileLayout {
  Eigen::Vector2d origin;
  double tile_m;
  int nx, ny;

  bool Contains(int x, int y) const { return x >= 0 && y >= 0 && x < nx && y < ny; }
  Eigen::Vector2i TileOf(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d q = (p - origin) / tile_m;
    return {int(std::floor(q.x())), int(std::floor(q.y()))};
  }
  Eigen::Vector2d Center(int x, int y) const {
    return origin + tile_m * Eigen::Vector2d(x + 0.5, y + 0.5);
  }
  std::size_t Index(int x, int y) const { return std::size_t(y) * nx + x; }
};

// The triangle's unit normal's |z| and its area projected on the floor.
struct Facing {
  double normal_z;
  double xy_area;
};
Facing FacingOf(const Triangle3d& t) {
  const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]);
  const double norm = n.norm();
  if (!(norm > 0.0)) return {0.0, 0.0};
  return {std::abs(n.z()) / norm, 0.5 * std::abs(n.z())};
}

std::vector<const Triangle3d*> HorizontalTriangles(const std::vector<Triangle3d>& triangles,
                                                   double min_normal_z) {
  std::vector<const Triangle3d*> out;
  for (const Triangle3d& t : triangles) {
    if (FacingOf(t).normal_z > min_normal_z) out.push_back(&t);
  }
  return out;
}

double CentroidZ(const Triangle3d& t) {
  return (t[0].z() + t[1].z() + t[2].z()) / 3.0;
}

// The lowest strong mode of the area-weighted histogram of the horizontal
// surfaces' heights, refined to their area-weighted mean around it.
double DominantLevel(const std::vector<const Triangle3d*>& horizontal) {
  if (horizontal.empty()) return kNaN;
  double z_min = std::numeric_limits<double>::infinity(), z_max = -z_min;
  for (const Triangle3d* t : horizontal) {
    z_min = std::min(z_min, CentroidZ(*t));
    z_max = std::max(z_max, CentroidZ(*t));
  }
  // Outliers far below or above must not make the histogram huge.
  const double bin = std::max(kLevelBinM, (z_max - z_min) / 100000.0);
  const int n = int((z_max - z_min) / bin) + 3;
  std::vector<double> weight(n, 0.0);
  for (const Triangle3d* t : horizontal) {
    weight[int((CentroidZ(*t) - z_min) / bin) + 1] += FacingOf(*t).xy_area;
  }
  // A [1 2 1] smoothing keeps a floor whose bumps straddle two bins one mode.
  std::vector<double> smooth(n, 0.0);
  for (int i = 1; i + 1 < n; ++i) smooth[i] = weight[i - 1] + 2 * weight[i] + weight[i + 1];
  const double strongest = *std::max_element(smooth.begin(), smooth.end());
  int mode = 1;
  for (int i = 1; i + 1 < n; ++i) {
    if (smooth[i] >= kStrongModeShare * strongest && smooth[i] >= smooth[i - 1] &&
        smooth[i] >= smooth[i + 1]) {
      mode = i;
      break;
    }
  }
  const double center = z_min + (mode - 1 + 0.5) * bin;
  double sum = 0.0, sum_w = 0.0;
  for (const Triangle3d* t : horizontal) {
    const double z = CentroidZ(*t);
    if (std::abs(z - center) > 1.5 * bin) continue;
    sum += FacingOf(*t).xy_area * z;
    sum_w += FacingOf(*t).xy_area;
  }
  return sum_w > 0.0 ? sum / sum_w : center;
}

// A CAD floor is a slab: its underside, facing down, lies below the floor a
// person stands on, and would be taken for the floor. Where the upward faces
// have their own floor level a little above (within a slab's thickness),
// only they are floor. A scan's normals may all point down (then there is no
// upward level near) or point into the room (then the ceiling's faces are
// dropped, which is right too).
void KeepTopsOfSlabs(std::vector<const Triangle3d*>* horizontal, double* level) {
  constexpr double kSlabM = 0.35;
  std::vector<const Triangle3d*> up;
  for (const Triangle3d* t : *horizontal) {
    if (((*t)[1] - (*t)[0]).cross((*t)[2] - (*t)[0]).z() > 0.0) up.push_back(t);
  }
  const double up_level = DominantLevel(up);
  if (!(up_level >= *level - 1e-6 && up_level <= *level + kSlabM)) return;
  *horizontal = std::move(up);
  *level = up_level;
}

// The height of the triangle's plane over q, if q is inside its xy shadow.
bool PlaneZAt(const Triangle3d& t, const Eigen::Vector2d& q, double* z) {
  const Eigen::Vector2d a = t[0].head<2>(), b = t[1].head<2>(), c = t[2].head<2>();
  const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
  if (det == 0.0) return false;
  const double l1 = ((q.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (q.y() - a.y())) / det;
  const double l2 = ((b.x() - a.x()) * (q.y() - a.y()) - (q.x() - a.x()) * (b.y() - a.y())) / det;
  const double l0 = 1.0 - l1 - l2;
  if (l0 < 0.0 || l1 < 0.0 || l2 < 0.0) return false;
  *z = l0 * t[0].z() + l1 * t[1].z() + l2 * t[2].z();
  return true;
}

// A small triangle gives one sample at its centroid; one over several tiles
// (a CAD floor of two triangles) one per tile centre it covers, so that
// every tile under it knows the floor.
void SampleTriangle(const Triangle3d& t, const TileLayout& tiles, std::vector<Sample>* out) {
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector3d& v : t) box.extend(v.head<2>());
  const Eigen::Vector2i lo = tiles.TileOf(box.min()), hi = tiles.TileOf(box.max());
  bool sampled = false;
  if (lo != hi) {
    for (int y = std::max(lo.y(), 0); y <= std::min(hi.y(), tiles.ny - 1); ++y) {
      for (int x = std::max(lo.x(), 0); x <= std::min(hi.x(), tiles.nx - 1); ++x) {
        double z;
        if (!PlaneZAt(t, tiles.Center(x, y), &z)) continue;
        out->push_back({tiles.Index(x, y), float(z), float(tiles.tile_m * tiles.tile_m)});
        sampled = true;
      }
    }
  }
  if (sampled) return;
  const Eigen::Vector2i c = tiles.TileOf(box.center());
  if (!tiles.Contains(c.x(), c.y())) return;
  out->push_back({tiles.Index(c.x(), c.y()), float(CentroidZ(t)), float(FacingOf(t).xy_area)});
}

// Per tile, the area-weighted median of its lowest surface: the samples at
// most kSurfaceThicknessM above its low quantile (a robust minimum: the
// lowest sample alone would follow the scan's noise down).
std::vector<float> TileFloors(std::vector<Sample> samples, std::size_t n_tiles) {
  std::vector<float> floors(n_tiles, float(kNaN));
  std::sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) {
    return a.tile != b.tile ? a.tile < b.tile : a.z < b.z;
  });
  for (std::size_t begin = 0; begin < samples.size();) {
    std::size_t end = begin;
    double total = 0.0;
    while (end < samples.size() && samples[end].tile == samples[begin].tile) {
      total += samples[end++].weight;
    }
    std::size_t at = begin;
    for (double acc = samples[at].weight; acc < kLowQuantile * total;) acc += samples[++at].weight;
    const float top = samples[at].z + float(kSurfaceThicknessM);
    double surface = 0.0;
    std::size_t last = begin;
    for (; last < end && samples[last].z <= top; ++last) surface += samples[last].weight;
    double acc = 0.0;
    std::size_t median = begin;
    while (median + 1 < last && acc + samples[median].weight < 0.5 * surface) {
      acc += samples[median++].weight;
    }
    floors[samples[begin].tile] = samples[median].z;
    begin = end;
  }
  return floors;
}

// The known values among the 3 x 3 tiles around (x, y), (x, y) included.
std::vector<float> KnownAround(const std::vector<float>& floors, const TileLayout& tiles, int x,
                               int y) {
  std::vector<float> known;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (!tiles.Contains(x + dx, y + dy)) continue;
      const float v = floors[tiles.Index(x + dx, y + dy)];
      if (!std::isnan(v)) known.push_back(v);
    }
  }
  return known;
}

float Median(std::vector<float> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Tiles with no sample (under a desk, a scan hole, under a wall) take the
// median of their known neighbours, one ring per pass: the floor reaches
// across gaps up to max_gap_m and no farther, so that the space outside the
// building and a void stay without floor.
void FillGaps(const TileLayout& tiles, double max_gap_m, std::vector<float>* floors) {
  const int passes = int(std::ceil(max_gap_m / (2.0 * tiles.tile_m) - 1e-9));
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<float> next = *floors;
    for (int y = 0; y < tiles.ny; ++y) {
      for (int x = 0; x < tiles.nx; ++x) {
        if (!std::isnan((*floors)[tiles.Index(x, y)])) continue;
        const std::vector<float> known = KnownAround(*floors, tiles, x, y);
        if (!known.empty()) next[tiles.Index(x, y)] = Median(known);
      }
    }
    *floors = std::move(next);
  }
}

// A tile far from the median of its neighbourhood (a low dais caught as
// floor, a scan artefact) takes that median. Only outliers are replaced: a
// median filter over all tiles would shave the tops of the floor's bumps.
void RejectOutliers(const TileLayout& tiles, std::vector<float>* floors) {
  std::vector<float> next = *floors;
  for (int y = 0; y < tiles.ny; ++y) {
    for (int x = 0; x < tiles.nx; ++x) {
      const float v = (*floors)[tiles.Index(x, y)];
      if (std::isnan(v)) continue;
      const std::vector<float> known = KnownAround(*floors, tiles, x, y);
      if (known.size() < 4) continue;
      const float median = Median(known);
      if (std::abs(v - median) > kOutlierM) next[tiles.Index(x, y)] = median;
    }
  }
  *floors = std::move(next);
}

}  // namespace

void FloorHeightParams::Validate() const {
  CheckParameter("floor tile_m", tile_m, tile_m > 0.0);
  CheckParameter("floor min_normal_z", min_normal_z, min_normal_z >= 0.0 && min_normal_z < 1.0);
  CheckParameter("floor level_window_m", level_window_m, level_window_m > 0.0);
  CheckParameter("floor max_gap_m", max_gap_m, max_gap_m >= 0.0);
}

FloorHeight FloorHeight::Estimate(const std::vector<Triangle3d>& triangles,
                                  const Eigen::AlignedBox2d& bounds,
                                  const FloorHeightParams& params) {
  params.Validate();
  FloorHeight out;
  out.origin_ = bounds.isEmpty() ? Eigen::Vector2d::Zero() : bounds.min();
  out.tile_m_ = params.tile_m;
  if (!bounds.isEmpty()) {
    out.tiles_x_ = std::max(1, int(std::ceil(bounds.sizes().x() / params.tile_m)));
    out.tiles_y_ = std::max(1, int(std::ceil(bounds.sizes().y() / params.tile_m)));
  }
  const TileLayout tiles{out.origin_, out.tile_m_, out.tiles_x_, out.tiles_y_};
  std::vector<const Triangle3d*> horizontal = HorizontalTriangles(triangles, params.min_normal_z);
  out.level_ = DominantLevel(horizontal);
  KeepTopsOfSlabs(&horizontal, &out.level_);

  std::vector<Sample> samples;
  for (const Triangle3d* t : horizontal) {
    if (std::abs(CentroidZ(*t) - out.level_) <= params.level_window_m) {
      SampleTriangle(*t, tiles, &samples);
    }
  }
  out.tiles_ = TileFloors(std::move(samples), std::size_t(tiles.nx) * tiles.ny);
  FillGaps(tiles, params.max_gap_m, &out.tiles_);
  RejectOutliers(tiles, &out.tiles_);
  return out;
}

double FloorHeight::At(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d q = (p - origin_) / tile_m_;
  const int tx = int(std::floor(q.x())), ty = int(std::floor(q.y()));
  if (tx < 0 || ty < 0 || tx >= tiles_x_ || ty >= tiles_y_ || std::isnan(TileAt(tx, ty))) {
    return kNaN;
  }
  // Bilinear between the four tile centres around p, over the known ones.
  const double u = q.x() - 0.5, v = q.y() - 0.5;
  const int x0 = int(std::floor(u)), y0 = int(std::floor(v));
  const double fx = u - x0, fy = v - y0;
  double sum = 0.0, sum_w = 0.0;
  for (int j = 0; j <= 1; ++j) {
    for (int i = 0; i <= 1; ++i) {
      const int x = std::clamp(x0 + i, 0, tiles_x_ - 1), y = std::clamp(y0 + j, 0, tiles_y_ - 1);
      const double f = TileAt(x, y);
      if (std::isnan(f)) continue;
      const double w = (i ? fx : 1.0 - fx) * (j ? fy : 1.0 - fy);
      sum += w * f;
      sum_w += w;
    }
  }
  return sum_w > 0.0 ? sum / sum_w : TileAt(tx, ty);
}

}  // namespace evacsim::engine
