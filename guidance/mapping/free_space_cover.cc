#include "guidance/mapping/free_space_cover.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace evacsim::guidance {
namespace {

constexpr int kHeadings = 16;
constexpr double kMinorFractions[] = {0.98, 0.85, 0.7, 0.55, 0.4};
constexpr double kShrink = 0.98;  // keeps blocked centres strictly outside

// The corners of the blocked cells that touch free space, and of the cells
// just outside the map, in buckets of a coarse grid so that the points near
// a seed are found without a scan of the map. Corners rather than centres:
// an ellipse clear of every corner contains no part of a blocked cell's edge,
// so a route leg inside it cannot clip a cell.
class BoundaryIndex {
 public:
  BoundaryIndex(const OccupancyGrid& g, const std::vector<bool>& blocked, int bucket_cells)
      : bucket_(bucket_cells),
        bw_((g.width + bucket_ - 1) / bucket_),
        bh_((g.height + bucket_ - 1) / bucket_),
        buckets_(size_t(bw_) * bh_) {
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        if (!blocked[size_t(y) * g.width + x]) continue;
        bool touches = false;
        for (int dy = -1; dy <= 1 && !touches; ++dy) {
          for (int dx = -1; dx <= 1 && !touches; ++dx) {
            const int nx = x + dx, ny = y + dy;
            touches = g.InBounds(nx, ny) && !blocked[size_t(ny) * g.width + nx];
          }
        }
        if (!touches) continue;
        for (double cy : {y - 0.5, y + 0.5}) {
          for (double cx : {x - 0.5, x + 0.5}) Add(g, {cx, cy});
        }
      }
    }
    for (int x = 0; x <= g.width; ++x) Add(g, {x - 0.5, -0.5}), Add(g, {x - 0.5, g.height - 0.5});
    for (int y = 0; y <= g.height; ++y) Add(g, {-0.5, y - 0.5}), Add(g, {g.width - 0.5, y - 0.5});
  }

  // The points in the buckets within `radius` cells of (cx, cy).
  void Near(int cx, int cy, int radius, std::vector<Eigen::Vector2d>* out) const {
    out->clear();
    const int r = radius / bucket_ + 1;
    const int bx = cx / bucket_, by = cy / bucket_;
    for (int y = std::max(0, by - r); y <= std::min(bh_ - 1, by + r); ++y) {
      for (int x = std::max(0, bx - r); x <= std::min(bw_ - 1, bx + r); ++x) {
        const auto& b = buckets_[size_t(y) * bw_ + x];
        out->insert(out->end(), b.begin(), b.end());
      }
    }
  }

 private:
  void Add(const OccupancyGrid& g, const Eigen::Vector2d& p) {
    const int bx = std::clamp(int(std::floor(p.x())), 0, g.width - 1) / bucket_;
    const int by = std::clamp(int(std::floor(p.y())), 0, g.height - 1) / bucket_;
    buckets_[size_t(by) * bw_ + bx].push_back(p);
  }

  int bucket_, bw_, bh_;
  std::vector<std::vector<Eigen::Vector2d>> buckets_;
};

// The largest-area ellipse centred at c (cell units) with minor axis <= r
// that keeps every point outside; r is at most the distance to the nearest.
Ellipse GrowEllipse(const Eigen::Vector2d& c, double r, double a_cap,
                    const std::vector<Eigen::Vector2d>& points) {
  double best_area = -1.0, best_a = r, best_b = r, best_t = 0.0;
  for (int h = 0; h < kHeadings; ++h) {
    const double t = M_PI * h / kHeadings;
    const double ct = std::cos(t), st = std::sin(t);
    for (double frac : kMinorFractions) {
      const double b = frac * r;
      double a2 = a_cap * a_cap;
      for (const Eigen::Vector2d& q : points) {
        const double dx = q.x() - c.x(), dy = q.y() - c.y();
        const double v = -st * dx + ct * dy;
        if (std::abs(v) >= b) continue;
        const double u = ct * dx + st * dy;
        a2 = std::min(a2, u * u / (1.0 - (v / b) * (v / b)));
      }
      const double a = std::max(b, std::sqrt(a2));
      if (a * b > best_area) best_area = a * b, best_a = a, best_b = b, best_t = t;
    }
  }
  return EllipseFromAxes(c, kShrink * best_a, kShrink * best_b, best_t);
}

// Calls visit(x, y) for each cell whose centre (in cell units) is inside e,
// those beyond the map included, stopping and returning false as soon as
// visit does.
template <typename Visit>
bool ForEachCellInside(const Ellipse& e, Visit visit) {
  const Eigen::Matrix2d inv = e.shape.inverse();
  const double ext_x = std::sqrt(inv(0, 0)), ext_y = std::sqrt(inv(1, 1));
  for (int y = int(std::floor(e.center.y() - ext_y)); y <= int(std::ceil(e.center.y() + ext_y));
       ++y) {
    for (int x = int(std::floor(e.center.x() - ext_x)); x <= int(std::ceil(e.center.x() + ext_x));
         ++x) {
      if (e.Level(Eigen::Vector2d(x, y)) <= 1.0 && !visit(x, y)) return false;
    }
  }
  return true;
}

}  // namespace

Cover CoverFreeSpace(const OccupancyGrid& g, const std::vector<bool>& blocked,
                     const std::vector<double>& clearance, const CoverParams& params) {
  const size_t n = size_t(g.width) * g.height;
  const double a_cap = params.max_semi_axis_m / g.resolution;
  BoundaryIndex boundary(g, blocked, 16);

  std::vector<int> order;
  for (size_t i = 0; i < n; ++i) {
    if (!blocked[i] && clearance[i] >= params.min_seed_clearance_cells) order.push_back(int(i));
  }
  const size_t free_cells = std::count(blocked.begin(), blocked.end(), false);
  // Largest clearance first; ties by index, so the result is deterministic.
  std::stable_sort(order.begin(), order.end(),
                   [&](int i, int j) { return clearance[i] > clearance[j]; });

  Cover cover;
  cover.owner.assign(n, -1);
  size_t covered = 0;
  std::vector<Eigen::Vector2d> near;
  std::vector<Ellipse> cell_ellipses;  // in cell units, centred on cell indices
  for (int seed : order) {
    if (cover.owner[seed] >= 0) continue;
    if (covered >= params.coverage_goal * free_cells) break;
    const int sx = seed % g.width, sy = seed / g.width;
    // The nearest corner is at least r - sqrt(2)/2 from the centre.
    const double r = clearance[seed] - M_SQRT1_2;
    boundary.Near(sx, sy, int(std::ceil(a_cap)) + 1, &near);
    Ellipse e = GrowEllipse(Eigen::Vector2d(sx, sy), r, a_cap, near);
    // Only the corners of blocked cells that touch free space were tested.
    // A thin ellipse can still slip between two of them into a blocked
    // region; it is shrunk until no blocked centre is inside.
    // The outside of the map counts as blocked: a needle-thin ellipse can slip
    // between the corner points there, with nothing beyond to stop it.
    while (!ForEachCellInside(
        e, [&](int x, int y) { return g.InBounds(x, y) && !blocked[size_t(y) * g.width + x]; })) {
      e.shape /= 0.9 * 0.9;
    }
    const int index = int(cell_ellipses.size());
    ForEachCellInside(e, [&](int x, int y) {
      const size_t i = size_t(y) * g.width + x;
      if (cover.owner[i] < 0) {
        cover.owner[i] = index;
        ++covered;
      }
      return true;
    });
    cell_ellipses.push_back(e);
  }
  // To the map frame: p = origin + res * (cell + 0.5).
  for (const Ellipse& e : cell_ellipses) {
    Ellipse m;
    m.center = g.origin + g.resolution * (e.center + Eigen::Vector2d(0.5, 0.5));
    m.shape = e.shape / (g.resolution * g.resolution);
    cover.ellipses.push_back(m);
  }
  cover.coverage = free_cells ? double(covered) / free_cells : 0.0;
  return cover;
}

}  // namespace evacsim::guidance
