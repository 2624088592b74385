#include "engine/world/geodesic.h"

#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace evacsim::engine {

double GridGeodesic(const guidance::OccupancyGrid& grid, const Eigen::Vector2d& from,
                    const Eigen::Vector2d& to) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Vector2i a = grid.CellOf(from), b = grid.CellOf(to);
  if (!grid.Free(a.x(), a.y()) || !grid.Free(b.x(), b.y())) return kInf;
  const int w = grid.width;
  const auto index = [w](int x, int y) { return std::size_t(y) * w + x; };
  std::vector<double> dist(grid.cells.size(), kInf);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[index(a.x(), a.y())] = 0.0;
  open.push({0.0, index(a.x(), a.y())});
  const std::size_t target = index(b.x(), b.y());
  while (!open.empty()) {
    const auto [d, at] = open.top();
    open.pop();
    if (d > dist[at]) continue;
    if (at == target) break;
    const int x = int(at % w), y = int(at / w);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !grid.Free(x + dx, y + dy)) continue;
        if (dx != 0 && dy != 0 && (!grid.Free(x + dx, y) || !grid.Free(x, y + dy))) continue;
        const double nd = d + (dx != 0 && dy != 0 ? M_SQRT2 : 1.0);
        const std::size_t next = index(x + dx, y + dy);
        if (nd < dist[next]) {
          dist[next] = nd;
          open.push({nd, next});
        }
      }
    }
  }
  if (std::isinf(dist[target])) return kInf;
  if (a == b) return (to - from).norm();
  // The cell path, read back from the distances, then pulled taut: from
  // each anchor, the farthest later point of the path in straight sight
  // over free cells. The 8-connected steps alone would overstate a straight
  // line at 22.5 degrees by 8 %.
  std::vector<Eigen::Vector2d> path = {to};
  for (std::size_t at = target; at != index(a.x(), a.y());) {
    const int x = int(at % w), y = int(at / w);
    std::size_t best = at;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !grid.InBounds(x + dx, y + dy)) continue;
        const std::size_t n = index(x + dx, y + dy);
        const double step = dx != 0 && dy != 0 ? M_SQRT2 : 1.0;
        if (std::abs(dist[n] + step - dist[at]) < 1e-9 && dist[n] < dist[best]) best = n;
      }
    }
    at = best;
    path.push_back(grid.CellCenter(int(at % w), int(at / w)));
  }
  path.back() = from;
  const auto clear = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    const double len = (q - p).norm();
    const int samples = int(std::ceil(len / (0.25 * grid.resolution)));
    for (int i = 1; i < samples; ++i) {
      if (!grid.FreeAt(p + (q - p) * (double(i) / samples))) return false;
    }
    return true;
  };
  double length = 0.0;
  for (std::size_t anchor = path.size() - 1; anchor > 0;) {
    std::size_t reach = anchor - 1;
    while (reach > 0 && clear(path[anchor], path[reach - 1])) --reach;
    length += (path[reach] - path[anchor]).norm();
    anchor = reach;
  }
  return length;
}

}  // namespace evacsim::engine
