#include "engine/geodesic.h"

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
  return dist[target] * grid.resolution + (grid.CellCenter(a.x(), a.y()) - from).norm() +
         (to - grid.CellCenter(b.x(), b.y())).norm();
}

}  // namespace evacsim::engine
